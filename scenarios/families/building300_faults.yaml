# The generated 300-node building (8 x 8 crosses) with a dumb navigation level and the robot's
# own faults (issue 11, part 4): missed landmarks at any cross, wrong turns, odometry drift;
# nothing placed in the world. What monitoring catches against plan_execute: docs/batch.md.
# Run it with:  tacnav batch --family scenarios/families/building300_faults.yaml --strategies plan_execute.pl monitored.pl --seeds 1-30
name: building300_faults
description: generated 300-node building, a hall to an object, a dumb navigation level that misses landmarks, turns wrong and drifts
map: ../maps/building300.yaml
strategy: monitored.pl
entry: navigate_to
time_limit: 900
navlevel: dumb
start: {choice: [hall1_6, hall4_1, hall6_6]}
goal: {choice: [obj0, obj1, obj2, obj3, obj4, obj5, obj6]}
faults:
  landmark_miss: 0.2
  wrong_turn: 0.1
  drift: 0.3
  drift_rate: 0.02
