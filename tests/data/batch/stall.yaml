# Batch test data: a scenario with a huge simulated-time limit, so that a strategy
# that its own limits cannot end (stalls.pl) is ended only by the hard timeout.
name: stall
map: ../../../scenarios/maps/irst.yaml
start: west_s
goal: west_n1
strategy: stalls.pl
seed: 1
time_limit: 10000000
