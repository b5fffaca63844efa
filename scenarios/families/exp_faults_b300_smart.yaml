# docs/experiments.md, claim 2: the generated 300-node building (8 x 8 crosses, 84 m a side) with
# a smart navigation level and the robot's own faults (navlevel/faults.py): longer routes through
# more crosses than on the IRST map. Nothing is placed in the world. The rates are those of
# building300_faults.yaml; exp_faults_b300_smart and exp_faults_b300_dumb differ only in navlevel.
# Regenerate the tables with:  make experiments   (bench/experiments.py)
name: exp_faults_b300_smart
description: generated 300-node building, a hall to an object, the robot's own faults, a smart navigation level
map: ../maps/building300.yaml
strategy: monitored.pl
entry: navigate_to
time_limit: 900
navlevel: smart
start: {choice: [hall1_6, hall4_1, hall6_6]}
goal: {choice: [obj0, obj1, obj2, obj3, obj4, obj5, obj6]}
faults:
  landmark_miss: 0.2
  wrong_turn: 0.1
  drift: 0.3
  drift_rate: 0.02
