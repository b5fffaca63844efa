# Batch test data: a short drive up the west corridor, no disturbance.
name: short_west
map: ../../../scenarios/maps/irst.yaml
start: west_s
goal: west_n1
strategy: plan_execute.pl
seed: 1
time_limit: 120
