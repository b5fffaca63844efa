params: {name: apart}
rooms:
  - name: west_room
    footprint: {type: box, dims: [2.0, 2.0]}
    pose: {position: {x: 0.0, y: 0.0}}
  - name: far_room
    footprint: {type: box, dims: [2.0, 2.0]}
    pose: {position: {x: 5.0, y: 5.0}}
hallways:
  - room_start: west_room
    room_end: far_room
    width: 0.8
    conn_method: auto
