# The robot's own faults (navlevel.faults) on a dumb navigation level: it misses the landmark of
# x_wc, where its first piece ends, drives on up the west corridor and reports success in x_nw.
# monitored.pl checks the position after each piece and replans from x_nw; plan_execute.pl, with
# the same seed, goes straight on at x_wc as well and ends in x_nw.
name: faults_monitored
description: A dumb navigation level that misses landmarks and turns wrong; monitoring catches it
map: maps/irst.yaml
start: reception
goal: office_e1
strategy: monitored.pl
navlevel: dumb
seed: 2
time_limit: 300
faults: {landmark_miss: 0.3, wrong_turn: 0.3}
