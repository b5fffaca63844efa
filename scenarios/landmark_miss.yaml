# The robot fails to recognise the landmark of the west-central crossing once and
# goes straight on up the west corridor; the smart navigation level notices it
# is off the path (lost), and the reactive strategy replans from where it is.
name: landmark_miss
description: A missed landmark, then replanning from the actual position
map: maps/irst.yaml
start: reception
goal: desk_c1
strategy: reactive.pl
seed: 6
time_limit: 300
events:
  - {landmark_miss: {node: x_wc, probability: 1.0, times: 1}}
