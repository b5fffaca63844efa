# A dense crowd that keeps closing up again in the west corridor: after repeated
# crowding failures the reactive strategy's global criterion switches to the
# least-crowded planner, which (with the crowding it has learned) goes round by
# the central and east corridors.
name: crowd_persist
description: A crowd persisting until the strategy switches to the least-crowded path
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: reactive.pl
seed: 5
time_limit: 600
events:
  - {at: 0, crowd: {node: west_n1, people: 7, duration: 550}}
