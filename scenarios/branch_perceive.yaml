# The branch-and-perceive strategy (section 4): all paths to the printer share
# reception, west_s, x_wc; the robot goes to x_wc, looks, sees the fixed
# obstacle in the west corridor and takes the best remaining path.
name: branch_perceive
description: Navigate the common subpath, perceive, choose the best remaining path
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: branch_perceive.pl
seed: 11
time_limit: 400
events:
  - {at: 0, fixed_obstacle: {arc: [x_wc, west_n1], where: 0.5}}
