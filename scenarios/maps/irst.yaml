# A simplified map of the IRST building (the paper's figure 3).
# Coordinates in metres; x grows east, y grows north. Corridors are 2 m wide.
# The west corridor runs north from the reception to the north-west corner;
# the central corridor joins it at x_wc to the east corridor at x_ec; the north
# corridor closes the ring. The printer UX stands in printer_room, off west_n2.
name: irst
crowding_expiry: 120
nodes:
  reception:    {type: open_space, x: 0.0,  y: 0.0,  size: [8.0, 6.0], landmarks: [desk], objects: [reception_desk]}
  west_s:       {type: corridor,   x: 0.0,  y: 6.5,  size: [2.0, 7.0]}
  x_wc:         {type: cross,      x: 0.0,  y: 11.0, size: [2.0, 2.0], landmarks: [sign_wc]}
  west_n1:      {type: corridor,   x: 0.0,  y: 15.0, size: [2.0, 6.0]}
  west_n2:      {type: corridor,   x: 0.0,  y: 21.0, size: [2.0, 6.0]}
  x_nw:         {type: cross,      x: 0.0,  y: 25.0, size: [2.0, 2.0], landmarks: [sign_nw]}
  north:        {type: corridor,   x: 10.0, y: 25.0, size: [18.0, 2.0]}
  x_ne:         {type: cross,      x: 20.0, y: 25.0, size: [2.0, 2.0], landmarks: [sign_ne]}
  east_n:       {type: corridor,   x: 20.0, y: 18.0, size: [2.0, 12.0]}
  x_ec:         {type: cross,      x: 20.0, y: 11.0, size: [2.0, 2.0], landmarks: [sign_ec]}
  central:      {type: corridor,   x: 10.0, y: 11.0, size: [18.0, 2.0]}
  printer_room: {type: room,       x: -3.0, y: 22.0, size: [4.0, 4.0], objects: [printer_ux]}
  office_w1:    {type: room,       x: -3.0, y: 7.0,  size: [4.0, 4.0], objects: [desk_w1]}
  office_c1:    {type: room,       x: 10.0, y: 8.0,  size: [4.0, 4.0], objects: [desk_c1]}
  office_e1:    {type: room,       x: 23.0, y: 18.0, size: [4.0, 4.0], objects: [desk_e1]}
  office_n1:    {type: room,       x: 6.0,  y: 28.0, size: [4.0, 4.0], objects: [desk_n1]}
  office_n2:    {type: room,       x: 14.0, y: 28.0, size: [4.0, 4.0], objects: [coffee_machine]}
  lab:          {type: room,       x: 10.0, y: 16.0, size: [8.0, 8.0], objects: [robot_bench]}
arcs:
  - {from: reception, to: west_s,  type: open}
  - {from: west_s,    to: x_wc,    type: open}
  - {from: x_wc,      to: west_n1, type: open}
  - {from: west_n1,   to: west_n2, type: open}
  - {from: west_n2,   to: x_nw,    type: open}
  - {from: x_nw,      to: north,   type: open}
  - {from: north,     to: x_ne,    type: open}
  - {from: x_ne,      to: east_n,  type: open}
  - {from: east_n,    to: x_ec,    type: open, costs: {crowding: 2.5}}
  - {from: x_ec,      to: central, type: open}
  - {from: central,   to: x_wc,    type: open, costs: {crowding: 1.0}}
  - {from: west_n2,   to: printer_room, type: door, width: 1.0}
  - {from: west_s,    to: office_w1,    type: door, width: 0.9}
  - {from: central,   to: office_c1,    type: door, width: 0.9}
  - {from: east_n,    to: office_e1,    type: door, width: 0.9}
  - {from: north,     to: office_n1,    type: door, width: 0.9}
  - {from: north,     to: office_n2,    type: door, width: 0.9}
  - {from: central,   to: lab,          type: door, width: 1.2}
