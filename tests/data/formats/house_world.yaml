# A small pyrobosim world written by hand after pyrobosim's world_schema:
# a kitchen and a bedroom that touch, a bathroom across a gap (a hallway),
# locations in the rooms and objects on the locations.
params:
  name: small_house
  object_radius: 0.05
  wall_height: 2.0

metadata:
  locations: $DATA/example_location_data.yaml
  objects: $DATA/example_object_data.yaml

robots:
  - name: robot
    radius: 0.1
    location: kitchen
    path_planner:
      type: rrt

rooms:
  - name: kitchen
    footprint:
      type: box
      dims: [4.0, 3.0]
    pose:
      position: {x: 2.0, y: 1.5}
    wall_width: 0.2
    color: red

  - name: bedroom
    footprint:
      type: box
      dims: [3.0, 4.0]
      offset: [5.5, 2.0]
    color: "#009900"

  - name: bathroom
    footprint:
      type: polygon
      coords: [[0.0, 5.0], [3.0, 5.0], [3.0, 7.0], [0.0, 7.0]]
    color: [0, 0, 0.6]

  - name: closet
    footprint:
      type: box
      dims: [2.0, 2.0]
    pose:
      position: {x: 6.0, y: 5.0}
      rotation_eul: {yaw: 90.0, angle_units: degrees}

hallways:
  - room_start: kitchen
    room_end: bedroom
    width: 0.9
    conn_method: auto
    is_open: true
    is_locked: false

  - room_start: kitchen
    room_end: bathroom
    width: 1.0
    conn_method: auto

  - room_start: bedroom
    room_end: closet
    width: 0.8
    conn_method: angle
    conn_angle: 0.0

locations:
  - name: table0
    category: table
    parent: kitchen
    pose:
      position: {x: 1.0, y: 1.0}
  - name: my_desk
    category: desk
    parent: bedroom
  - category: counter
    parent: bathroom

objects:
  - category: banana
    parent: table0
  - name: gala
    category: apple
    parent: table0
  - category: banana
    parent: my_desk
  - category: water
    parent: [table0, my_desk]
