# The IRST building with exactly one fixed obstacle on the shortest route and nothing else:
# what perceiving at a branch point can do (issue 11, part 3; docs/batch.md).
# Run it with:  tacnav batch --family scenarios/families/irst_one_obstacle.yaml --strategies branch_perceive.pl --seeds 1-40
name: irst_one_obstacle
description: IRST map, random start and goal, one fixed obstacle on the shortest route
map: ../maps/irst.yaml
strategy: branch_perceive.pl
entry: navigate_to
time_limit: 400
navlevel: smart
start: {choice: [reception, office_w1, lab, office_c1]}
goal: {choice: [printer_ux, coffee_machine, desk_e1, desk_n1, robot_bench]}
reachable: true
disturbances:
  fixed_obstacle:
    count: 1
    arcs: {on_route: [corridor, cross]}
    where: {uniform: [0.3, 0.7]}
    at: 0
