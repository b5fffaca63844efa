# A generated 300-node building (scenarios/maps/building300.yaml: 8 x 8 crosses, 84 m a side)
# with random disturbances: each seed draws a start hall, a goal object and the disturbances
# of one concrete scenario (numpy default_rng(seed)).
# Run it with:  tacnav batch --family scenarios/families/building300.yaml --seeds 1-20
# Format: reasoner/batch/family.py (docs/batch.md).
name: building300
description: generated 300-node building, a hall to an object, obstacles, crowds, an emergency stop, missed landmarks
map: ../maps/building300.yaml
strategy: reactive.pl
entry: navigate_to
time_limit: 900
navlevel: smart
start: {choice: [hall1_6, hall4_1, hall6_6]}
goal: {choice: [obj0, obj1, obj2, obj3, obj4, obj5, obj6]}
reachable: true
disturbances:
  fixed_obstacle:                     # on the shortest route, so that it matters
    count: {integers: [0, 2]}
    arcs: {on_route: [corridor, cross]}
    where: {uniform: [0.3, 0.7]}
    at: 0
  crowd:
    count: {integers: [0, 2]}
    nodes: {on_route: [corridor]}
    people: {integers: [3, 6]}
    at: {uniform: [0, 90]}
    duration: {uniform: [30, 120]}
  emergency_stop:
    count: {integers: [0, 1]}
    at: {uniform: [5, 90]}
    duration: {uniform: [2, 8]}
  landmark_miss:
    count: {integers: [0, 2]}
    nodes: {on_route: [cross]}
    probability: {uniform: [0.5, 1.0]}
    times: 1
