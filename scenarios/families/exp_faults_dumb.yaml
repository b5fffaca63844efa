# docs/experiments.md, claims 2 and 3: a dumb navigation level that misses landmarks.
# Each seed: a start and a goal on the IRST map and one or two crosses of the shortest route
# where the robot misses the landmark (each once, with probability 0.5-1); nothing placed
# in the world. exp_faults_smart and exp_faults_dumb differ only in navlevel: one seed draws
# the same scenario in both.
# Regenerate the tables with:  make experiments   (bench/experiments.py)
name: exp_faults_dumb
description: IRST map, random start and goal, missed landmarks on the route, a dumb navigation level
map: ../maps/irst.yaml
strategy: monitored.pl
entry: navigate_to
time_limit: 400
navlevel: dumb
start: {choice: [reception, office_w1, lab, office_c1]}
goal: {choice: [printer_ux, coffee_machine, desk_e1, desk_n1, robot_bench]}
disturbances:
  landmark_miss:
    count: {integers: [1, 2]}
    nodes: {on_route: [cross]}
    probability: {uniform: [0.5, 1.0]}
    times: 1
