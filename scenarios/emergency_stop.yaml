# Someone presses the emergency button while the robot drives up the west
# corridor; the reactive strategy waits and restarts the navigation.
name: emergency_stop
description: An emergency stop, then a restart
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: reactive.pl
seed: 2
time_limit: 300
events:
  - {at: 12, emergency_stop: {duration: 5}}
