# No disturbance: the typical plan-execute strategy of section 4 reaches the printer.
name: plain
description: Reception to the printer with no disturbance
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: plan_execute.pl
seed: 1
time_limit: 200
