# Belief revision in one run (the paper, section 3.1): a crowding failure is a
# temporary belief, a fixed obstacle a persistent one. A meeting in the west
# corridor stops the robot twice on west_n1-west_n2: the reactive strategy
# records two crowding descriptions and switches to the least-crowded planner;
# belief revision, when it plans, makes the arc inaccessible until the
# crowding expires (the map's crowding_expiry, 120 s). On the way round, a
# fixed obstacle in the north corridor blocks the way to x_nw: it is recorded
# where it stands (block_transit/3). No way is left but through the crowded
# arc, so the strategy waits, revising its beliefs every 10 s, until the
# crowding belief expires and the arc comes back (result.json's revisions),
# while the obstacle's transit stays blocked (blocked_transits); the meeting
# is over by then, and the robot goes back through the west corridor.
name: crowd_expiry
description: A crowd's arc comes back after its expiry, a fixed obstacle stays
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: reactive.pl
seed: 10
time_limit: 600
events:
  - {at: 0, crowd: {node: west_n1, people: 7, duration: 150, ignores_beeper: true}}
  - {at: 0, fixed_obstacle: {arc: [x_ne, north], where: 0.5}}
