# The paper's section 6 session: reach the laser printer UX from the reception.
# A fixed obstacle stands in the west corridor just past its crossing with the
# central corridor; the reactive strategy recognises it as fixed, cuts the arc
# x_wc-west_n1 and replans along the central, east, north and west corridors.
name: irst_printer
description: The paper's example navigation (section 6)
map: maps/irst.yaml
start: reception
goal: printer_ux
strategy: reactive.pl
entry: navigate_to
seed: 7
time_limit: 400
navlevel: smart
events:
  - {at: 0, fixed_obstacle: {arc: [x_wc, west_n1], where: 0.3}}
