# The shape of the paper's figure 4, as a small map (the move operations' examples and tests).
# c1 (corridor) runs north to the cross x1, where w1 leaves on the left (west); c2 goes on
# north to the cross x2, where c3 leaves on the left; c3 has the doors of r1 (north side)
# and r2 (south side).
name: figure4
nodes:
  c1: {type: corridor, x: 0.0,  y: 0.0,  size: [2.0, 10.0]}
  x1: {type: cross,    x: 0.0,  y: 6.0,  size: [2.0, 2.0]}
  w1: {type: corridor, x: -6.0, y: 6.0,  size: [10.0, 2.0]}
  c2: {type: corridor, x: 0.0,  y: 12.0, size: [2.0, 10.0]}
  x2: {type: cross,    x: 0.0,  y: 18.0, size: [2.0, 2.0]}
  c3: {type: corridor, x: -6.0, y: 18.0, size: [10.0, 2.0]}
  r1: {type: room,     x: -4.0, y: 21.0, size: [4.0, 4.0]}
  r2: {type: room,     x: -8.0, y: 15.0, size: [4.0, 4.0]}
arcs:
  - {from: c1, to: x1, type: open}
  - {from: x1, to: w1, type: open}
  - {from: x1, to: c2, type: open}
  - {from: c2, to: x2, type: open}
  - {from: x2, to: c3, type: open}
  - {from: c3, to: r1, type: door}
  - {from: c3, to: r2, type: door}
