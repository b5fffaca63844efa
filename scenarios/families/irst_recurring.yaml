# The IRST building where the same thing keeps happening: a push-cart is parked in the west
# corridor, just past its crossing with the central corridor (x_wc-west_n1), in every scenario,
# and a crowd may mill about in the central corridor. Each seed draws a start, a goal and the
# crowd. A strategy that remembers (tacnav batch --learn, learning.pl) meets the cart once and
# then plans round it from the start; one that does not meets it on every run whose shortest
# route goes that way.
# Run it with:  tacnav batch --family scenarios/families/irst_recurring.yaml --seeds 1-12 --learn
# Format: reasoner/batch/family.py (docs/batch.md).
name: irst_recurring
description: IRST map, random start and goal; a fixed obstacle always at x_wc-west_n1; maybe a crowd in the central corridor
map: ../maps/irst.yaml
strategy: learning.pl
entry: navigate_to
time_limit: 400
navlevel: smart
start: {choice: [reception, office_w1, office_c1, lab]}
goal: {choice: [printer_ux, desk_n1, printer_ux, coffee_machine]}
reachable: true
disturbances:
  fixed_obstacle:
    count: 1
    arcs: [[x_wc, west_n1]]
    where: {uniform: [0.3, 0.6]}
    at: 0
  crowd:
    count: {integers: [0, 1]}
    nodes: [central]
    people: {integers: [3, 5]}
    at: {uniform: [0, 40]}
    duration: {uniform: [20, 60]}
