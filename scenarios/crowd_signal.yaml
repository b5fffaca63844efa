# A group of people in the west corridor blocks the way; they are not a fixed
# obstacle, so the reactive strategy signals the robot's presence (the beeper),
# the people step aside, and the navigation is retried along the same path.
name: crowd_signal
description: A crowd cleared by signalling the robot's presence
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: reactive.pl
seed: 4
time_limit: 400
events:
  - {at: 0, crowd: {node: west_n1, people: 7, duration: 300}}
