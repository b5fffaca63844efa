# docs/experiments.md, claims 1 and 4: branch-and-perceive against plan-then-execute in a
# domain the map does not predict. Each seed: a start and a goal on the IRST map, exactly one
# fixed obstacle on the geometrically shortest route (so plan-then-execute always meets it:
# the family is built to be unpredictable for a planner that trusts the map), and maybe a crowd
# on that route. A smart navigation level and no robot faults: what differs is the world.
# Regenerate the tables with:  make experiments   (bench/experiments.py)
name: exp_unpredictable
description: IRST map, random start and goal, one fixed obstacle and maybe a crowd on the shortest route
map: ../maps/irst.yaml
strategy: branch_perceive_paper.pl
entry: navigate_to
time_limit: 400
navlevel: smart
start: {choice: [reception, office_w1, lab, office_c1]}
goal: {choice: [printer_ux, coffee_machine, desk_e1, desk_n1]}   # not robot_bench: office_c1 to the lab has no arc for an obstacle
reachable: true
disturbances:
  fixed_obstacle:
    count: 1
    arcs: {on_route: [corridor, cross]}
    where: {uniform: [0.3, 0.7]}
    at: 0
  crowd:
    count: {integers: [0, 1]}
    nodes: {on_route: [corridor]}
    people: {integers: [3, 6]}
    at: {uniform: [0, 60]}
    duration: {uniform: [20, 90]}
