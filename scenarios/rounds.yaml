# Ward rounds (strategies/rounds.pl): five stops in no particular order, the cheapest
# order chosen by the Held-Karp planner from where the robot is before each leg, and
# back to the lobby (args: [lobby], the entry point navigate_to(Stops, End)). The
# office's only door is blocked: the desk is skipped, the rounds go on and end as
# failure with the reason skipped_stops([desk]).
name: rounds
description: Unordered rounds; one stop behind a blocked door is skipped and reported
map: maps/ward.yaml
start: lobby
goal: [bed_101, linen_shelf, bed_102, desk, medicine_cabinet]
strategy: rounds.pl
args: [lobby]
seed: 1
time_limit: 900
events:
  - {at: 0, fixed_obstacle: {arc: [corridor_s, office], where: 0.5}}
