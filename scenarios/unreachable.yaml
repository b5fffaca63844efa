# Both ways out of the west-central crossing towards the printer are blocked by
# fixed obstacles: after cutting both arcs the strategy finds no path and the
# run ends as a failure with that reason, not a hang.
name: unreachable
description: An unreachable goal ends as failure with the reason
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: reactive.pl
seed: 8
time_limit: 400
events:
  - {at: 0, fixed_obstacle: {arc: [x_wc, west_n1], where: 0.3}}
  - {at: 0, fixed_obstacle: {arc: [x_wc, central], where: 0.3}}
