# docs/experiments.md, claim 4: what branch-and-perceive costs when nothing is in the way.
# Each seed: a start and a goal on the IRST map, no disturbance, a smart navigation level.
# Regenerate the tables with:  make experiments   (bench/experiments.py)
name: exp_quiet
description: IRST map, random start and goal, nothing in the way
map: ../maps/irst.yaml
strategy: branch_perceive_paper.pl
entry: navigate_to
time_limit: 400
navlevel: smart
start: {choice: [reception, office_w1, lab, office_c1]}
goal: {choice: [printer_ux, coffee_machine, desk_e1, desk_n1, robot_bench]}
