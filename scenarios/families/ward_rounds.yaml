# The ward map (objects with positions) with goal lists: each seed draws two to four stops,
# in the order drawn, and maybe a fixed obstacle and a crowd on the route through them.
# tour.pl visits them in that order, rounds.pl in the cheapest order (and back to the start):
#   tacnav batch --family scenarios/families/ward_rounds.yaml --strategies tour.pl rounds.pl --seeds 1-20
# Format: reasoner/batch/family.py (docs/batch.md, "Lists of goals").
name: ward_rounds
description: Ward map, a list of two to four stops; maybe a fixed obstacle and a crowd on the route
map: ../maps/ward.yaml
strategy: tour.pl
time_limit: 900
start: {choice: [lobby, office]}
goal: {stops: {from: [bed_101, bed_102, desk, medicine_cabinet, linen_shelf], count: {integers: [2, 4]}}}
reachable: true
disturbances:
  fixed_obstacle:
    count: {integers: [0, 1]}
    arcs: {on_route: [corridor, cross]}
    where: {uniform: [0.3, 0.7]}
    at: 0
  crowd:
    count: {integers: [0, 1]}
    nodes: {on_route: [corridor]}
    people: {integers: [3, 5]}
    at: {uniform: [0, 60]}
    duration: {uniform: [20, 90]}
