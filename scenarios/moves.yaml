# Navigation given as move operations (section 7): the route to the coffee
# machine is described as a person would ("follow the corridor to ..."), then
# executed move by move.
name: moves
description: Navigation by move operations
map: maps/irst.yaml
start: reception
goal: coffee_machine
strategy: moves.pl
seed: 12
time_limit: 300
