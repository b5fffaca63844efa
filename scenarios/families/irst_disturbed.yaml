# The IRST building (the paper's figure 3) with random disturbances: each seed draws
# a start, a goal and the disturbances of one concrete scenario (numpy default_rng(seed)).
# Run it with:  tacnav batch --family scenarios/families/irst_disturbed.yaml --seeds 1-20
# Format: reasoner/batch/family.py (docs/batch.md).
name: irst_disturbed
description: IRST map, random start and goal; on the shortest route, maybe a fixed obstacle, a crowd, a missed landmark; maybe an emergency stop
map: ../maps/irst.yaml
strategy: reactive.pl
entry: navigate_to
time_limit: 400
navlevel: smart
start: {choice: [reception, office_w1, lab, office_c1]}
goal: {choice: [printer_ux, coffee_machine, desk_e1, desk_n1, robot_bench]}
reachable: true
disturbances:
  fixed_obstacle:                     # blocks its passage: the strategy must find another way
    count: {integers: [0, 1]}
    arcs: {on_route: [corridor, cross]} # on the shortest route from start to goal, so that it matters
    where: {uniform: [0.3, 0.7]}
    at: 0                             # there from the start, as in the paper
  crowd:                              # people milling about in an area for a while
    count: {integers: [0, 1]}
    nodes: {on_route: [corridor]}
    people: {integers: [3, 6]}
    at: {uniform: [0, 60]}
    duration: {uniform: [20, 90]}
  emergency_stop:
    count: {integers: [0, 1]}
    at: {uniform: [5, 60]}
    duration: {uniform: [2, 8]}
  landmark_miss:                      # the robot goes straight on at a cross instead of turning
    count: {integers: [0, 1]}
    nodes: {on_route: [cross]}
    probability: {uniform: [0.5, 1.0]}
    times: 1
