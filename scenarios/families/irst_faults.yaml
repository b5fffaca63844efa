# The IRST building with a dumb navigation level and the robot's own faults (issue 11, part 4):
# missed landmarks at any cross, wrong turns, odometry drift; nothing placed in the world.
# What monitoring (monitored.pl's position checks) catches, against plan_execute.pl: docs/batch.md.
# Run it with:  tacnav batch --family scenarios/families/irst_faults.yaml --strategies plan_execute.pl monitored.pl --seeds 1-40
name: irst_faults
description: IRST map, random start and goal, a dumb navigation level that misses landmarks, turns wrong and drifts
map: ../maps/irst.yaml
strategy: monitored.pl
entry: navigate_to
time_limit: 400
navlevel: dumb
start: {choice: [reception, office_w1, lab, office_c1]}
goal: {choice: [printer_ux, coffee_machine, desk_e1, desk_n1, robot_bench]}
faults:
  landmark_miss: 0.3
  wrong_turn: 0.2
  drift: 0.5
  drift_rate: 0.02
