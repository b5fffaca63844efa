# docs/experiments.md, claims 2 and 3: a smart navigation level with the robot's own faults
# (navlevel/faults.py): at any cross it passes it may miss the landmark, where its path turns it
# may turn the wrong way, between landmarks its dead reckoning may drift. Nothing is placed in
# the world. The rates are those of irst_faults.yaml. exp_faults_smart and exp_faults_dumb
# differ only in navlevel: one seed draws the same scenario in both.
# Regenerate the tables with:  make experiments   (bench/experiments.py)
name: exp_faults_smart
description: IRST map, random start and goal, the robot's own faults, a smart navigation level
map: ../maps/irst.yaml
strategy: monitored.pl
entry: navigate_to
time_limit: 400
navlevel: smart
start: {choice: [reception, office_w1, lab, office_c1]}
goal: {choice: [printer_ux, coffee_machine, desk_e1, desk_n1]}   # not robot_bench: office_c1 to the lab passes no cross
faults:
  landmark_miss: 0.3
  wrong_turn: 0.2
  drift: 0.5
  drift_rate: 0.02
