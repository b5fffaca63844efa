# An ordered tour of the ward (strategies/tour.pl): the medicine cabinet, the bed in
# ward 102, the office's desk, the bed in ward 101. A fixed obstacle blocks the north
# corridor at its east end: the leg to ward 102 fails there, the arc is cut, and the
# rest is planned again round the south corridor. Each leg ends at the object (the
# desk has no position: the office's centre), within 1 m of it.
name: tour
description: An ordered tour with a fixed obstacle on the way to the second stop
map: maps/ward.yaml
start: lobby
goal: [medicine_cabinet, bed_102, desk, bed_101]
strategy: tour.pl
seed: 1
time_limit: 900
events:
  - {at: 0, fixed_obstacle: {arc: [corridor_n, x_e], where: 0.3}}
