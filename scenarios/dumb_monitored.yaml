# A dumb navigation level (no self-monitoring) misses the turn at the west-central
# crossing and reports success wherever it stops. The monitored strategy steps
# the path in straight pieces and checks the position after each, so it reaches
# the office; run it with --strategy plan_execute.pl to see the plain strategy fail.
name: dumb_monitored
description: Monitoring a dumb navigation level (monitored.pl succeeds where plan_execute.pl fails)
map: maps/irst.yaml
start: reception
goal: desk_c1
strategy: monitored.pl
seed: 9
time_limit: 300
navlevel: dumb
events:
  - {landmark_miss: {node: x_wc, probability: 1.0, times: 1}}
