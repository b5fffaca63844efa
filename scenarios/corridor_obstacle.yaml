# A fixed obstacle stands inside the central corridor, between the robot and the
# lab's door. The navigation fails on the arc central-lab (the passage the robot
# was heading for); cutting that arc would leave no path, since the door is the
# lab's only one. The reactive strategy records the obstacle where it stands
# (block_transit/3: inside central, between its passages to x_wc and to lab),
# so the planner, starting on the robot's side of it, leaves the corridor the
# way it came, goes round the ring and enters the central corridor again from
# its east end, on the door's side of the obstacle.
name: corridor_obstacle
description: An obstacle inside a corridor, before a room's only door; the room reached round the ring
map: maps/irst.yaml
start: office_w1
goal: robot_bench
strategy: reactive.pl
seed: 13
time_limit: 400
events:
  - {at: 0, fixed_obstacle: {arc: [x_wc, central], where: 0.55}}
