# A low box (below the sonar ring, so the ultrasound cannot see it) lies across
# the west corridor: the robot bumps into it. Bumpers are handled like an
# obstacle: one retry, then the arc is cut and the strategy replans.
name: bumper
description: A bumper hit on an obstacle the sonar cannot see
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: reactive.pl
seed: 4
time_limit: 400
events:
  - {at: 0, fixed_obstacle: {arc: [west_n1, west_n2], where: 0.4, height: 0.15}}
