# A small hospital floor for tours: a lobby, a ring of corridors (west hall, north
# corridor, east hall, south corridor) and five rooms, each with one door.
# Objects with a position ({name: [x, y]}) are goals the robot must reach within 1 m
# of; a bare name (the office's desk) only says which room holds it.
name: ward
nodes:
  lobby:        {type: open_space, x: 0.0,  y: 0.0,  size: [6.0, 6.0], landmarks: [reception_sign]}
  hall_w:       {type: corridor,   x: 0.0,  y: 6.0,  size: [2.0, 6.0]}
  x_w:          {type: cross,      x: 0.0,  y: 10.0, size: [2.0, 2.0]}
  corridor_n:   {type: corridor,   x: 8.0,  y: 10.0, size: [14.0, 2.0]}
  x_e:          {type: cross,      x: 16.0, y: 10.0, size: [2.0, 2.0]}
  hall_e:       {type: corridor,   x: 16.0, y: 6.0,  size: [2.0, 6.0]}
  x_se:         {type: cross,      x: 16.0, y: 2.0,  size: [2.0, 2.0]}
  corridor_s:   {type: corridor,   x: 9.0,  y: 2.0,  size: [12.0, 2.0]}
  pharmacy:     {type: room,       x: 8.0,  y: 13.5, size: [4.0, 5.0], objects: {medicine_cabinet: [9.4, 15.4]}}
  ward_101:     {type: room,       x: -3.0, y: 6.0,  size: [4.0, 4.0], objects: [{bed_101: [-4.2, 7.0]}, chair_101]}
  ward_102:     {type: room,       x: 19.0, y: 6.0,  size: [4.0, 4.0], objects: [{bed_102: [20.0, 4.8]}]}
  office:       {type: room,       x: 9.0,  y: -1.0, size: [4.0, 4.0], objects: [desk]}
  store:        {type: room,       x: 13.0, y: 13.5, size: [4.0, 5.0], objects: {linen_shelf: [13.0, 15.5]}}
arcs:
  - {from: lobby,      to: hall_w,     type: open}
  - {from: hall_w,     to: x_w,        type: open}
  - {from: x_w,        to: corridor_n, type: open}
  - {from: corridor_n, to: x_e,        type: open}
  - {from: x_e,        to: hall_e,     type: open}
  - {from: hall_e,     to: x_se,       type: open}
  - {from: x_se,       to: corridor_s, type: open}
  - {from: corridor_s, to: lobby,      type: open}
  - {from: corridor_n, to: pharmacy,   type: door, width: 1.0}
  - {from: corridor_n, to: store,      type: door, width: 1.0}
  - {from: hall_w,     to: ward_101,   type: door, width: 1.0}
  - {from: hall_e,     to: ward_102,   type: door, width: 1.0}
  - {from: corridor_s, to: office,     type: door, width: 1.0}
