# A meeting in the west corridor: the people stay where they are even when the
# robot beeps. After repeated crowding failures the reactive strategy's global
# criterion switches to the least-crowded planner, which (with the crowding the
# map has learned on the west corridor) goes round by the central, east and
# north corridors.
name: crowd_persist
description: A crowd persisting until the strategy switches to the least-crowded path
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: reactive.pl
seed: 10
time_limit: 600
events:
  - {at: 0, crowd: {node: west_n1, people: 7, duration: 550, ignores_beeper: true}}
