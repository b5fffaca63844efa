# An obstacle inside the long north corridor, between the robot and the only
# door of office_n1 (seed 7 of the irst_disturbed family, with the monitored
# strategy). The navigation fails on the arc north-office_n1, the passage the
# robot was heading for. Cutting that arc (what every strategy did before the
# map could locate an obstacle) leaves the room no way in: no_path. The
# strategy records the obstacle where it stands instead (block_transit/3:
# inside north, between its passages to x_ne and to office_n1), so the
# planner leaves the corridor the way the robot came, goes round the ring and
# enters the north corridor again from its west end, on the door's side.
name: north_obstacle
description: An obstacle inside the north corridor, before a room's only door; the room reached from the corridor's other end
map: maps/irst.yaml
start: office_c1
goal: desk_n1
strategy: monitored.pl
seed: 7
time_limit: 400
events:
  - {at: 0, fixed_obstacle: {arc: [x_ne, north], where: 0.39}}
