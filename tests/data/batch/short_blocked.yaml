# Batch test data: the paper's obstacle just past x_wc, from the west corridor's south end.
# plan_execute fails at the obstacle; reactive cuts the arc and goes round the ring.
name: short_blocked
map: ../../../scenarios/maps/irst.yaml
start: west_s
goal: west_n2
strategy: reactive.pl
seed: 1
time_limit: 300
events:
  - {at: 0, fixed_obstacle: {arc: [x_wc, west_n1], where: 0.3}}
