# Branch-and-perceive must judge the arc its path takes next, not the one straight ahead
# (issue 11): the obstacle stands in the west corridor, just past x_wc, straight ahead of a
# robot coming up from the reception; the cheapest path to office_e1 turns right at x_wc,
# into the central corridor, which is clear.
name: misattribution
description: An obstacle straight ahead at the branch point, the cheapest path turning away from it
map: maps/irst.yaml
start: reception
goal: office_e1
strategy: branch_perceive.pl
seed: 5
time_limit: 400
events:
  - {at: 0, fixed_obstacle: {arc: [x_wc, west_n1], where: 0.5}}
