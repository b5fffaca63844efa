# A generated 300-node building (rings of corridors, crosses, halls, rooms with doors),
# made by planning.generate, then written out so that it stays fixed:
#   .venv/bin/python -c "import yaml; from planning.generate import building_dict; \
#     print(yaml.safe_dump(building_dict(300, seed=1, name='building300'), sort_keys=False))"
# Used by the scenario family scenarios/families/building300.yaml.
name: building300
nodes:
  x0_0: {type: cross, x: 0.0, y: 0.0, size: [2.0, 2.0]}
  x0_1: {type: cross, x: 12.0, y: 0.0, size: [2.0, 2.0]}
  x0_2: {type: cross, x: 24.0, y: 0.0, size: [2.0, 2.0]}
  x0_3: {type: cross, x: 36.0, y: 0.0, size: [2.0, 2.0]}
  x0_4: {type: cross, x: 48.0, y: 0.0, size: [2.0, 2.0]}
  x0_5: {type: cross, x: 60.0, y: 0.0, size: [2.0, 2.0]}
  x0_6: {type: cross, x: 72.0, y: 0.0, size: [2.0, 2.0]}
  x0_7: {type: cross, x: 84.0, y: 0.0, size: [2.0, 2.0]}
  x1_0: {type: cross, x: 0.0, y: 12.0, size: [2.0, 2.0]}
  x1_1: {type: cross, x: 12.0, y: 12.0, size: [2.0, 2.0]}
  x1_2: {type: cross, x: 24.0, y: 12.0, size: [2.0, 2.0]}
  x1_3: {type: cross, x: 36.0, y: 12.0, size: [2.0, 2.0]}
  x1_4: {type: cross, x: 48.0, y: 12.0, size: [2.0, 2.0]}
  x1_5: {type: cross, x: 60.0, y: 12.0, size: [2.0, 2.0]}
  x1_6: {type: cross, x: 72.0, y: 12.0, size: [2.0, 2.0]}
  x1_7: {type: cross, x: 84.0, y: 12.0, size: [2.0, 2.0]}
  x2_0: {type: cross, x: 0.0, y: 24.0, size: [2.0, 2.0]}
  x2_1: {type: cross, x: 12.0, y: 24.0, size: [2.0, 2.0]}
  x2_2: {type: cross, x: 24.0, y: 24.0, size: [2.0, 2.0]}
  x2_3: {type: cross, x: 36.0, y: 24.0, size: [2.0, 2.0]}
  x2_4: {type: cross, x: 48.0, y: 24.0, size: [2.0, 2.0]}
  x2_5: {type: cross, x: 60.0, y: 24.0, size: [2.0, 2.0]}
  x2_6: {type: cross, x: 72.0, y: 24.0, size: [2.0, 2.0]}
  x2_7: {type: cross, x: 84.0, y: 24.0, size: [2.0, 2.0]}
  x3_0: {type: cross, x: 0.0, y: 36.0, size: [2.0, 2.0]}
  x3_1: {type: cross, x: 12.0, y: 36.0, size: [2.0, 2.0]}
  x3_2: {type: cross, x: 24.0, y: 36.0, size: [2.0, 2.0]}
  x3_3: {type: cross, x: 36.0, y: 36.0, size: [2.0, 2.0]}
  x3_4: {type: cross, x: 48.0, y: 36.0, size: [2.0, 2.0]}
  x3_5: {type: cross, x: 60.0, y: 36.0, size: [2.0, 2.0]}
  x3_6: {type: cross, x: 72.0, y: 36.0, size: [2.0, 2.0]}
  x3_7: {type: cross, x: 84.0, y: 36.0, size: [2.0, 2.0]}
  x4_0: {type: cross, x: 0.0, y: 48.0, size: [2.0, 2.0]}
  x4_1: {type: cross, x: 12.0, y: 48.0, size: [2.0, 2.0]}
  x4_2: {type: cross, x: 24.0, y: 48.0, size: [2.0, 2.0]}
  x4_3: {type: cross, x: 36.0, y: 48.0, size: [2.0, 2.0]}
  x4_4: {type: cross, x: 48.0, y: 48.0, size: [2.0, 2.0]}
  x4_5: {type: cross, x: 60.0, y: 48.0, size: [2.0, 2.0]}
  x4_6: {type: cross, x: 72.0, y: 48.0, size: [2.0, 2.0]}
  x4_7: {type: cross, x: 84.0, y: 48.0, size: [2.0, 2.0]}
  x5_0: {type: cross, x: 0.0, y: 60.0, size: [2.0, 2.0]}
  x5_1: {type: cross, x: 12.0, y: 60.0, size: [2.0, 2.0]}
  x5_2: {type: cross, x: 24.0, y: 60.0, size: [2.0, 2.0]}
  x5_3: {type: cross, x: 36.0, y: 60.0, size: [2.0, 2.0]}
  x5_4: {type: cross, x: 48.0, y: 60.0, size: [2.0, 2.0]}
  x5_5: {type: cross, x: 60.0, y: 60.0, size: [2.0, 2.0]}
  x5_6: {type: cross, x: 72.0, y: 60.0, size: [2.0, 2.0]}
  x5_7: {type: cross, x: 84.0, y: 60.0, size: [2.0, 2.0]}
  x6_0: {type: cross, x: 0.0, y: 72.0, size: [2.0, 2.0]}
  x6_1: {type: cross, x: 12.0, y: 72.0, size: [2.0, 2.0]}
  x6_2: {type: cross, x: 24.0, y: 72.0, size: [2.0, 2.0]}
  x6_3: {type: cross, x: 36.0, y: 72.0, size: [2.0, 2.0]}
  x6_4: {type: cross, x: 48.0, y: 72.0, size: [2.0, 2.0]}
  x6_5: {type: cross, x: 60.0, y: 72.0, size: [2.0, 2.0]}
  x6_6: {type: cross, x: 72.0, y: 72.0, size: [2.0, 2.0]}
  x6_7: {type: cross, x: 84.0, y: 72.0, size: [2.0, 2.0]}
  x7_0: {type: cross, x: 0.0, y: 84.0, size: [2.0, 2.0]}
  x7_1: {type: cross, x: 12.0, y: 84.0, size: [2.0, 2.0]}
  x7_2: {type: cross, x: 24.0, y: 84.0, size: [2.0, 2.0]}
  x7_3: {type: cross, x: 36.0, y: 84.0, size: [2.0, 2.0]}
  x7_4: {type: cross, x: 48.0, y: 84.0, size: [2.0, 2.0]}
  x7_5: {type: cross, x: 60.0, y: 84.0, size: [2.0, 2.0]}
  x7_6: {type: cross, x: 72.0, y: 84.0, size: [2.0, 2.0]}
  x7_7: {type: cross, x: 84.0, y: 84.0, size: [2.0, 2.0]}
  h0_0a: {type: corridor, x: 3.5, y: 0.0, size: [5.0, 2.0]}
  h0_0b: {type: corridor, x: 8.5, y: 0.0, size: [5.0, 2.0]}
  h0_1: {type: corridor, x: 18.0, y: 0.0, size: [10.0, 2.0]}
  h0_2a: {type: corridor, x: 27.5, y: 0.0, size: [5.0, 2.0]}
  h0_2b: {type: corridor, x: 32.5, y: 0.0, size: [5.0, 2.0]}
  h0_4: {type: corridor, x: 54.0, y: 0.0, size: [10.0, 2.0]}
  h0_5: {type: corridor, x: 66.0, y: 0.0, size: [10.0, 2.0]}
  h0_6: {type: corridor, x: 78.0, y: 0.0, size: [10.0, 2.0]}
  h1_0a: {type: corridor, x: 3.5, y: 12.0, size: [5.0, 2.0]}
  h1_0b: {type: corridor, x: 8.5, y: 12.0, size: [5.0, 2.0]}
  h1_3: {type: corridor, x: 42.0, y: 12.0, size: [10.0, 2.0]}
  h1_5a: {type: corridor, x: 63.5, y: 12.0, size: [5.0, 2.0]}
  h1_5b: {type: corridor, x: 68.5, y: 12.0, size: [5.0, 2.0]}
  h1_6a: {type: corridor, x: 75.5, y: 12.0, size: [5.0, 2.0]}
  h1_6b: {type: corridor, x: 80.5, y: 12.0, size: [5.0, 2.0]}
  h2_0a: {type: corridor, x: 3.5, y: 24.0, size: [5.0, 2.0]}
  h2_0b: {type: corridor, x: 8.5, y: 24.0, size: [5.0, 2.0]}
  h2_2a: {type: corridor, x: 27.5, y: 24.0, size: [5.0, 2.0]}
  h2_2b: {type: corridor, x: 32.5, y: 24.0, size: [5.0, 2.0]}
  h2_3: {type: corridor, x: 42.0, y: 24.0, size: [10.0, 2.0]}
  h2_5: {type: corridor, x: 66.0, y: 24.0, size: [10.0, 2.0]}
  h2_6a: {type: corridor, x: 75.5, y: 24.0, size: [5.0, 2.0]}
  h2_6b: {type: corridor, x: 80.5, y: 24.0, size: [5.0, 2.0]}
  h3_0: {type: corridor, x: 6.0, y: 36.0, size: [10.0, 2.0]}
  h3_1a: {type: corridor, x: 15.5, y: 36.0, size: [5.0, 2.0]}
  h3_1b: {type: corridor, x: 20.5, y: 36.0, size: [5.0, 2.0]}
  h3_2a: {type: corridor, x: 27.5, y: 36.0, size: [5.0, 2.0]}
  h3_2b: {type: corridor, x: 32.5, y: 36.0, size: [5.0, 2.0]}
  h3_3: {type: corridor, x: 42.0, y: 36.0, size: [10.0, 2.0]}
  h3_4: {type: corridor, x: 54.0, y: 36.0, size: [10.0, 2.0]}
  h3_6: {type: corridor, x: 78.0, y: 36.0, size: [10.0, 2.0]}
  h4_0a: {type: corridor, x: 3.5, y: 48.0, size: [5.0, 2.0]}
  h4_0b: {type: corridor, x: 8.5, y: 48.0, size: [5.0, 2.0]}
  h4_1a: {type: corridor, x: 15.5, y: 48.0, size: [5.0, 2.0]}
  h4_1b: {type: corridor, x: 20.5, y: 48.0, size: [5.0, 2.0]}
  h4_2: {type: corridor, x: 30.0, y: 48.0, size: [10.0, 2.0]}
  h4_3a: {type: corridor, x: 39.5, y: 48.0, size: [5.0, 2.0]}
  h4_3b: {type: corridor, x: 44.5, y: 48.0, size: [5.0, 2.0]}
  h4_4: {type: corridor, x: 54.0, y: 48.0, size: [10.0, 2.0]}
  h4_6: {type: corridor, x: 78.0, y: 48.0, size: [10.0, 2.0]}
  h5_0: {type: corridor, x: 6.0, y: 60.0, size: [10.0, 2.0]}
  h5_1: {type: corridor, x: 18.0, y: 60.0, size: [10.0, 2.0]}
  h5_2: {type: corridor, x: 30.0, y: 60.0, size: [10.0, 2.0]}
  h5_4a: {type: corridor, x: 51.5, y: 60.0, size: [5.0, 2.0]}
  h5_4b: {type: corridor, x: 56.5, y: 60.0, size: [5.0, 2.0]}
  h5_5: {type: corridor, x: 66.0, y: 60.0, size: [10.0, 2.0]}
  h5_6: {type: corridor, x: 78.0, y: 60.0, size: [10.0, 2.0]}
  h6_0: {type: corridor, x: 6.0, y: 72.0, size: [10.0, 2.0]}
  h6_1a: {type: corridor, x: 15.5, y: 72.0, size: [5.0, 2.0]}
  h6_1b: {type: corridor, x: 20.5, y: 72.0, size: [5.0, 2.0]}
  h6_2a: {type: corridor, x: 27.5, y: 72.0, size: [5.0, 2.0]}
  h6_2b: {type: corridor, x: 32.5, y: 72.0, size: [5.0, 2.0]}
  h6_3a: {type: corridor, x: 39.5, y: 72.0, size: [5.0, 2.0]}
  h6_3b: {type: corridor, x: 44.5, y: 72.0, size: [5.0, 2.0]}
  h6_4: {type: corridor, x: 54.0, y: 72.0, size: [10.0, 2.0]}
  h6_5: {type: corridor, x: 66.0, y: 72.0, size: [10.0, 2.0]}
  h6_6: {type: corridor, x: 78.0, y: 72.0, size: [10.0, 2.0]}
  h7_0: {type: corridor, x: 6.0, y: 84.0, size: [10.0, 2.0]}
  h7_1a: {type: corridor, x: 15.5, y: 84.0, size: [5.0, 2.0]}
  h7_1b: {type: corridor, x: 20.5, y: 84.0, size: [5.0, 2.0]}
  h7_2: {type: corridor, x: 30.0, y: 84.0, size: [10.0, 2.0]}
  h7_3: {type: corridor, x: 42.0, y: 84.0, size: [10.0, 2.0]}
  h7_5a: {type: corridor, x: 63.5, y: 84.0, size: [5.0, 2.0]}
  h7_5b: {type: corridor, x: 68.5, y: 84.0, size: [5.0, 2.0]}
  h7_6: {type: corridor, x: 78.0, y: 84.0, size: [10.0, 2.0]}
  v0_0: {type: corridor, x: 0.0, y: 6.0, size: [2.0, 10.0]}
  v0_1: {type: corridor, x: 12.0, y: 6.0, size: [2.0, 10.0]}
  v0_2a: {type: corridor, x: 24.0, y: 3.5, size: [2.0, 5.0]}
  v0_2b: {type: corridor, x: 24.0, y: 8.5, size: [2.0, 5.0]}
  v0_3: {type: corridor, x: 36.0, y: 6.0, size: [2.0, 10.0]}
  v0_4: {type: corridor, x: 48.0, y: 6.0, size: [2.0, 10.0]}
  v0_6: {type: corridor, x: 72.0, y: 6.0, size: [2.0, 10.0]}
  v1_1a: {type: corridor, x: 12.0, y: 15.5, size: [2.0, 5.0]}
  v1_1b: {type: corridor, x: 12.0, y: 20.5, size: [2.0, 5.0]}
  v1_3: {type: corridor, x: 36.0, y: 18.0, size: [2.0, 10.0]}
  v1_5: {type: corridor, x: 60.0, y: 18.0, size: [2.0, 10.0]}
  v1_7a: {type: corridor, x: 84.0, y: 15.5, size: [2.0, 5.0]}
  v1_7b: {type: corridor, x: 84.0, y: 20.5, size: [2.0, 5.0]}
  v2_1a: {type: corridor, x: 12.0, y: 27.5, size: [2.0, 5.0]}
  v2_1b: {type: corridor, x: 12.0, y: 32.5, size: [2.0, 5.0]}
  v2_2a: {type: corridor, x: 24.0, y: 27.5, size: [2.0, 5.0]}
  v2_2b: {type: corridor, x: 24.0, y: 32.5, size: [2.0, 5.0]}
  v2_3: {type: corridor, x: 36.0, y: 30.0, size: [2.0, 10.0]}
  v2_4: {type: corridor, x: 48.0, y: 30.0, size: [2.0, 10.0]}
  v2_6: {type: corridor, x: 72.0, y: 30.0, size: [2.0, 10.0]}
  v2_7a: {type: corridor, x: 84.0, y: 27.5, size: [2.0, 5.0]}
  v2_7b: {type: corridor, x: 84.0, y: 32.5, size: [2.0, 5.0]}
  v3_1: {type: corridor, x: 12.0, y: 42.0, size: [2.0, 10.0]}
  v3_2: {type: corridor, x: 24.0, y: 42.0, size: [2.0, 10.0]}
  v3_3a: {type: corridor, x: 36.0, y: 39.5, size: [2.0, 5.0]}
  v3_3b: {type: corridor, x: 36.0, y: 44.5, size: [2.0, 5.0]}
  v3_4: {type: corridor, x: 48.0, y: 42.0, size: [2.0, 10.0]}
  v3_6: {type: corridor, x: 72.0, y: 42.0, size: [2.0, 10.0]}
  v4_1: {type: corridor, x: 12.0, y: 54.0, size: [2.0, 10.0]}
  v4_2: {type: corridor, x: 24.0, y: 54.0, size: [2.0, 10.0]}
  v4_3: {type: corridor, x: 36.0, y: 54.0, size: [2.0, 10.0]}
  v4_4: {type: corridor, x: 48.0, y: 54.0, size: [2.0, 10.0]}
  v4_6a: {type: corridor, x: 72.0, y: 51.5, size: [2.0, 5.0]}
  v4_6b: {type: corridor, x: 72.0, y: 56.5, size: [2.0, 5.0]}
  v4_7: {type: corridor, x: 84.0, y: 54.0, size: [2.0, 10.0]}
  v5_0: {type: corridor, x: 0.0, y: 66.0, size: [2.0, 10.0]}
  v5_2: {type: corridor, x: 24.0, y: 66.0, size: [2.0, 10.0]}
  v5_3: {type: corridor, x: 36.0, y: 66.0, size: [2.0, 10.0]}
  v5_4: {type: corridor, x: 48.0, y: 66.0, size: [2.0, 10.0]}
  v5_7a: {type: corridor, x: 84.0, y: 63.5, size: [2.0, 5.0]}
  v5_7b: {type: corridor, x: 84.0, y: 68.5, size: [2.0, 5.0]}
  v6_1a: {type: corridor, x: 12.0, y: 75.5, size: [2.0, 5.0]}
  v6_1b: {type: corridor, x: 12.0, y: 80.5, size: [2.0, 5.0]}
  v6_2: {type: corridor, x: 24.0, y: 78.0, size: [2.0, 10.0]}
  v6_3: {type: corridor, x: 36.0, y: 78.0, size: [2.0, 10.0]}
  v6_4: {type: corridor, x: 48.0, y: 78.0, size: [2.0, 10.0]}
  v6_5a: {type: corridor, x: 60.0, y: 75.5, size: [2.0, 5.0]}
  v6_5b: {type: corridor, x: 60.0, y: 80.5, size: [2.0, 5.0]}
  v6_6: {type: corridor, x: 72.0, y: 78.0, size: [2.0, 10.0]}
  v6_7: {type: corridor, x: 84.0, y: 78.0, size: [2.0, 10.0]}
  hall1_6: {type: open_space, x: 78.0, y: 18.0, size: [10.0, 10.0]}
  hall4_1: {type: open_space, x: 18.0, y: 54.0, size: [10.0, 10.0]}
  hall6_6: {type: open_space, x: 78.0, y: 78.0, size: [10.0, 10.0]}
  r0_0_0: {type: room, x: 3.5, y: 3.5, size: [5.0, 5.0]}
  r0_0_2: {type: room, x: 3.5, y: 8.5, size: [5.0, 5.0]}
  r0_0_3: {type: room, x: 8.5, y: 8.5, size: [5.0, 5.0]}
  r0_1_0: {type: room, x: 15.5, y: 3.5, size: [5.0, 5.0]}
  r0_1_1: {type: room, x: 20.5, y: 3.5, size: [5.0, 5.0]}
  r0_2_2: {type: room, x: 27.5, y: 8.5, size: [5.0, 5.0]}
  r0_3_0: {type: room, x: 39.5, y: 3.5, size: [5.0, 5.0]}
  r0_3_2: {type: room, x: 39.5, y: 8.5, size: [5.0, 5.0]}
  r0_4_2: {type: room, x: 51.5, y: 8.5, size: [5.0, 5.0]}
  r0_5_0: {type: room, x: 63.5, y: 3.5, size: [5.0, 5.0], objects: [obj0]}
  r0_5_1: {type: room, x: 68.5, y: 3.5, size: [5.0, 5.0]}
  r0_5_2: {type: room, x: 63.5, y: 8.5, size: [5.0, 5.0]}
  r0_5_3: {type: room, x: 68.5, y: 8.5, size: [5.0, 5.0]}
  r0_6_0: {type: room, x: 75.5, y: 3.5, size: [5.0, 5.0]}
  r0_6_2: {type: room, x: 75.5, y: 8.5, size: [5.0, 5.0], objects: [obj1]}
  r0_6_3: {type: room, x: 80.5, y: 8.5, size: [5.0, 5.0]}
  r1_0_0: {type: room, x: 3.5, y: 15.5, size: [5.0, 5.0]}
  r1_0_2: {type: room, x: 3.5, y: 20.5, size: [5.0, 5.0]}
  r1_0_3: {type: room, x: 8.5, y: 20.5, size: [5.0, 5.0]}
  r1_2_2: {type: room, x: 27.5, y: 20.5, size: [5.0, 5.0]}
  r1_5_0: {type: room, x: 63.5, y: 15.5, size: [5.0, 5.0]}
  r1_5_1: {type: room, x: 68.5, y: 15.5, size: [5.0, 5.0]}
  r1_5_3: {type: room, x: 68.5, y: 20.5, size: [5.0, 5.0]}
  r2_0_0: {type: room, x: 3.5, y: 27.5, size: [5.0, 5.0]}
  r2_0_1: {type: room, x: 8.5, y: 27.5, size: [5.0, 5.0]}
  r2_0_3: {type: room, x: 8.5, y: 32.5, size: [5.0, 5.0]}
  r2_1_1: {type: room, x: 20.5, y: 27.5, size: [5.0, 5.0]}
  r2_1_2: {type: room, x: 15.5, y: 32.5, size: [5.0, 5.0]}
  r2_2_0: {type: room, x: 27.5, y: 27.5, size: [5.0, 5.0]}
  r2_2_1: {type: room, x: 32.5, y: 27.5, size: [5.0, 5.0]}
  r2_2_2: {type: room, x: 27.5, y: 32.5, size: [5.0, 5.0]}
  r2_2_3: {type: room, x: 32.5, y: 32.5, size: [5.0, 5.0]}
  r2_3_0: {type: room, x: 39.5, y: 27.5, size: [5.0, 5.0]}
  r2_3_1: {type: room, x: 44.5, y: 27.5, size: [5.0, 5.0]}
  r2_3_2: {type: room, x: 39.5, y: 32.5, size: [5.0, 5.0], objects: [obj2]}
  r2_3_3: {type: room, x: 44.5, y: 32.5, size: [5.0, 5.0]}
  r2_4_0: {type: room, x: 51.5, y: 27.5, size: [5.0, 5.0]}
  r2_4_2: {type: room, x: 51.5, y: 32.5, size: [5.0, 5.0]}
  r2_4_3: {type: room, x: 56.5, y: 32.5, size: [5.0, 5.0]}
  r2_5_1: {type: room, x: 68.5, y: 27.5, size: [5.0, 5.0]}
  r2_5_3: {type: room, x: 68.5, y: 32.5, size: [5.0, 5.0]}
  r2_6_2: {type: room, x: 75.5, y: 32.5, size: [5.0, 5.0]}
  r3_0_0: {type: room, x: 3.5, y: 39.5, size: [5.0, 5.0], objects: [obj3]}
  r3_0_1: {type: room, x: 8.5, y: 39.5, size: [5.0, 5.0]}
  r3_0_2: {type: room, x: 3.5, y: 44.5, size: [5.0, 5.0]}
  r3_0_3: {type: room, x: 8.5, y: 44.5, size: [5.0, 5.0]}
  r3_1_0: {type: room, x: 15.5, y: 39.5, size: [5.0, 5.0]}
  r3_1_1: {type: room, x: 20.5, y: 39.5, size: [5.0, 5.0]}
  r3_1_2: {type: room, x: 15.5, y: 44.5, size: [5.0, 5.0]}
  r3_1_3: {type: room, x: 20.5, y: 44.5, size: [5.0, 5.0]}
  r3_2_0: {type: room, x: 27.5, y: 39.5, size: [5.0, 5.0]}
  r3_2_1: {type: room, x: 32.5, y: 39.5, size: [5.0, 5.0], objects: [obj4]}
  r3_2_2: {type: room, x: 27.5, y: 44.5, size: [5.0, 5.0]}
  r3_2_3: {type: room, x: 32.5, y: 44.5, size: [5.0, 5.0]}
  r3_3_1: {type: room, x: 44.5, y: 39.5, size: [5.0, 5.0]}
  r3_3_2: {type: room, x: 39.5, y: 44.5, size: [5.0, 5.0]}
  r3_3_3: {type: room, x: 44.5, y: 44.5, size: [5.0, 5.0]}
  r3_4_0: {type: room, x: 51.5, y: 39.5, size: [5.0, 5.0]}
  r3_4_1: {type: room, x: 56.5, y: 39.5, size: [5.0, 5.0]}
  r3_4_2: {type: room, x: 51.5, y: 44.5, size: [5.0, 5.0]}
  r3_4_3: {type: room, x: 56.5, y: 44.5, size: [5.0, 5.0]}
  r3_5_3: {type: room, x: 68.5, y: 44.5, size: [5.0, 5.0]}
  r3_6_0: {type: room, x: 75.5, y: 39.5, size: [5.0, 5.0]}
  r3_6_1: {type: room, x: 80.5, y: 39.5, size: [5.0, 5.0]}
  r3_6_3: {type: room, x: 80.5, y: 44.5, size: [5.0, 5.0]}
  r4_0_0: {type: room, x: 3.5, y: 51.5, size: [5.0, 5.0]}
  r4_0_1: {type: room, x: 8.5, y: 51.5, size: [5.0, 5.0]}
  r4_0_3: {type: room, x: 8.5, y: 56.5, size: [5.0, 5.0]}
  r4_2_1: {type: room, x: 32.5, y: 51.5, size: [5.0, 5.0]}
  r4_2_2: {type: room, x: 27.5, y: 56.5, size: [5.0, 5.0]}
  r4_2_3: {type: room, x: 32.5, y: 56.5, size: [5.0, 5.0]}
  r4_3_1: {type: room, x: 44.5, y: 51.5, size: [5.0, 5.0]}
  r4_4_0: {type: room, x: 51.5, y: 51.5, size: [5.0, 5.0]}
  r4_4_1: {type: room, x: 56.5, y: 51.5, size: [5.0, 5.0]}
  r4_4_2: {type: room, x: 51.5, y: 56.5, size: [5.0, 5.0]}
  r4_5_1: {type: room, x: 68.5, y: 51.5, size: [5.0, 5.0]}
  r4_5_2: {type: room, x: 63.5, y: 56.5, size: [5.0, 5.0]}
  r4_5_3: {type: room, x: 68.5, y: 56.5, size: [5.0, 5.0]}
  r4_6_0: {type: room, x: 75.5, y: 51.5, size: [5.0, 5.0]}
  r4_6_1: {type: room, x: 80.5, y: 51.5, size: [5.0, 5.0]}
  r4_6_2: {type: room, x: 75.5, y: 56.5, size: [5.0, 5.0]}
  r4_6_3: {type: room, x: 80.5, y: 56.5, size: [5.0, 5.0]}
  r5_0_0: {type: room, x: 3.5, y: 63.5, size: [5.0, 5.0]}
  r5_0_1: {type: room, x: 8.5, y: 63.5, size: [5.0, 5.0]}
  r5_0_3: {type: room, x: 8.5, y: 68.5, size: [5.0, 5.0]}
  r5_1_1: {type: room, x: 20.5, y: 63.5, size: [5.0, 5.0]}
  r5_1_2: {type: room, x: 15.5, y: 68.5, size: [5.0, 5.0]}
  r5_2_0: {type: room, x: 27.5, y: 63.5, size: [5.0, 5.0]}
  r5_2_1: {type: room, x: 32.5, y: 63.5, size: [5.0, 5.0]}
  r5_2_2: {type: room, x: 27.5, y: 68.5, size: [5.0, 5.0]}
  r5_3_0: {type: room, x: 39.5, y: 63.5, size: [5.0, 5.0]}
  r5_3_1: {type: room, x: 44.5, y: 63.5, size: [5.0, 5.0]}
  r5_3_2: {type: room, x: 39.5, y: 68.5, size: [5.0, 5.0]}
  r5_3_3: {type: room, x: 44.5, y: 68.5, size: [5.0, 5.0]}
  r5_4_0: {type: room, x: 51.5, y: 63.5, size: [5.0, 5.0]}
  r5_4_1: {type: room, x: 56.5, y: 63.5, size: [5.0, 5.0], objects: [obj5]}
  r5_4_2: {type: room, x: 51.5, y: 68.5, size: [5.0, 5.0]}
  r5_4_3: {type: room, x: 56.5, y: 68.5, size: [5.0, 5.0]}
  r5_5_3: {type: room, x: 68.5, y: 68.5, size: [5.0, 5.0]}
  r5_6_0: {type: room, x: 75.5, y: 63.5, size: [5.0, 5.0]}
  r5_6_1: {type: room, x: 80.5, y: 63.5, size: [5.0, 5.0]}
  r5_6_3: {type: room, x: 80.5, y: 68.5, size: [5.0, 5.0]}
  r6_0_1: {type: room, x: 8.5, y: 75.5, size: [5.0, 5.0]}
  r6_0_2: {type: room, x: 3.5, y: 80.5, size: [5.0, 5.0]}
  r6_1_0: {type: room, x: 15.5, y: 75.5, size: [5.0, 5.0]}
  r6_1_2: {type: room, x: 15.5, y: 80.5, size: [5.0, 5.0], objects: [obj6]}
  r6_2_1: {type: room, x: 32.5, y: 75.5, size: [5.0, 5.0]}
  r6_2_2: {type: room, x: 27.5, y: 80.5, size: [5.0, 5.0]}
  r6_2_3: {type: room, x: 32.5, y: 80.5, size: [5.0, 5.0]}
  r6_3_0: {type: room, x: 39.5, y: 75.5, size: [5.0, 5.0]}
  r6_3_1: {type: room, x: 44.5, y: 75.5, size: [5.0, 5.0]}
  r6_3_2: {type: room, x: 39.5, y: 80.5, size: [5.0, 5.0]}
  r6_3_3: {type: room, x: 44.5, y: 80.5, size: [5.0, 5.0]}
  r6_4_0: {type: room, x: 51.5, y: 75.5, size: [5.0, 5.0]}
  r6_4_1: {type: room, x: 56.5, y: 75.5, size: [5.0, 5.0]}
  r6_4_3: {type: room, x: 56.5, y: 80.5, size: [5.0, 5.0]}
  r6_5_0: {type: room, x: 63.5, y: 75.5, size: [5.0, 5.0]}
  r6_5_1: {type: room, x: 68.5, y: 75.5, size: [5.0, 5.0]}
arcs:
  - {from: x0_0, to: h0_0a, type: open, costs: {crowding: 2.3}}
  - {from: h0_0a, to: h0_0b, type: open, costs: {crowding: 1.0}}
  - {from: h0_0b, to: x0_1, type: open}
  - {from: x0_1, to: h0_1, type: open}
  - {from: h0_1, to: x0_2, type: open}
  - {from: x0_2, to: h0_2a, type: open}
  - {from: h0_2a, to: h0_2b, type: open}
  - {from: h0_2b, to: x0_3, type: open}
  - {from: x0_4, to: h0_4, type: open}
  - {from: h0_4, to: x0_5, type: open, costs: {crowding: 2.4}}
  - {from: x0_5, to: h0_5, type: open}
  - {from: h0_5, to: x0_6, type: open, costs: {crowding: 2.8}}
  - {from: x0_6, to: h0_6, type: open}
  - {from: h0_6, to: x0_7, type: open}
  - {from: x1_0, to: h1_0a, type: open}
  - {from: h1_0a, to: h1_0b, type: open, costs: {crowding: 2.1}}
  - {from: h1_0b, to: x1_1, type: open}
  - {from: x1_3, to: h1_3, type: open}
  - {from: h1_3, to: x1_4, type: open, costs: {crowding: 2.0}}
  - {from: x1_5, to: h1_5a, type: open, costs: {crowding: 1.5}}
  - {from: h1_5a, to: h1_5b, type: open, costs: {crowding: 2.5}}
  - {from: h1_5b, to: x1_6, type: open, costs: {crowding: 2.4}}
  - {from: x1_6, to: h1_6a, type: open}
  - {from: h1_6a, to: h1_6b, type: open}
  - {from: h1_6b, to: x1_7, type: open}
  - {from: x2_0, to: h2_0a, type: open}
  - {from: h2_0a, to: h2_0b, type: open, costs: {crowding: 1.8}}
  - {from: h2_0b, to: x2_1, type: open, costs: {crowding: 1.6}}
  - {from: x2_2, to: h2_2a, type: open}
  - {from: h2_2a, to: h2_2b, type: open, costs: {crowding: 2.7}}
  - {from: h2_2b, to: x2_3, type: open}
  - {from: x2_3, to: h2_3, type: open}
  - {from: h2_3, to: x2_4, type: open}
  - {from: x2_5, to: h2_5, type: open}
  - {from: h2_5, to: x2_6, type: open}
  - {from: x2_6, to: h2_6a, type: open}
  - {from: h2_6a, to: h2_6b, type: open}
  - {from: h2_6b, to: x2_7, type: open}
  - {from: x3_0, to: h3_0, type: open}
  - {from: h3_0, to: x3_1, type: open}
  - {from: x3_1, to: h3_1a, type: open, costs: {crowding: 1.1}}
  - {from: h3_1a, to: h3_1b, type: open}
  - {from: h3_1b, to: x3_2, type: open}
  - {from: x3_2, to: h3_2a, type: open, costs: {crowding: 2.1}}
  - {from: h3_2a, to: h3_2b, type: open}
  - {from: h3_2b, to: x3_3, type: open}
  - {from: x3_3, to: h3_3, type: open}
  - {from: h3_3, to: x3_4, type: open}
  - {from: x3_4, to: h3_4, type: open}
  - {from: h3_4, to: x3_5, type: open}
  - {from: x3_6, to: h3_6, type: open}
  - {from: h3_6, to: x3_7, type: open}
  - {from: x4_0, to: h4_0a, type: open}
  - {from: h4_0a, to: h4_0b, type: open}
  - {from: h4_0b, to: x4_1, type: open, costs: {crowding: 0.6}}
  - {from: x4_1, to: h4_1a, type: open}
  - {from: h4_1a, to: h4_1b, type: open, costs: {crowding: 0.5}}
  - {from: h4_1b, to: x4_2, type: open}
  - {from: x4_2, to: h4_2, type: open, costs: {crowding: 1.9}}
  - {from: h4_2, to: x4_3, type: open, costs: {crowding: 2.7}}
  - {from: x4_3, to: h4_3a, type: open}
  - {from: h4_3a, to: h4_3b, type: open, costs: {crowding: 1.0}}
  - {from: h4_3b, to: x4_4, type: open}
  - {from: x4_4, to: h4_4, type: open}
  - {from: h4_4, to: x4_5, type: open}
  - {from: x4_6, to: h4_6, type: open, costs: {crowding: 0.5}}
  - {from: h4_6, to: x4_7, type: open, costs: {crowding: 0.7}}
  - {from: x5_0, to: h5_0, type: open}
  - {from: h5_0, to: x5_1, type: open}
  - {from: x5_1, to: h5_1, type: open}
  - {from: h5_1, to: x5_2, type: open}
  - {from: x5_2, to: h5_2, type: open}
  - {from: h5_2, to: x5_3, type: open}
  - {from: x5_4, to: h5_4a, type: open}
  - {from: h5_4a, to: h5_4b, type: open}
  - {from: h5_4b, to: x5_5, type: open}
  - {from: x5_5, to: h5_5, type: open}
  - {from: h5_5, to: x5_6, type: open}
  - {from: x5_6, to: h5_6, type: open}
  - {from: h5_6, to: x5_7, type: open}
  - {from: x6_0, to: h6_0, type: open}
  - {from: h6_0, to: x6_1, type: open}
  - {from: x6_1, to: h6_1a, type: open}
  - {from: h6_1a, to: h6_1b, type: open}
  - {from: h6_1b, to: x6_2, type: open}
  - {from: x6_2, to: h6_2a, type: open}
  - {from: h6_2a, to: h6_2b, type: open}
  - {from: h6_2b, to: x6_3, type: open}
  - {from: x6_3, to: h6_3a, type: open}
  - {from: h6_3a, to: h6_3b, type: open}
  - {from: h6_3b, to: x6_4, type: open}
  - {from: x6_4, to: h6_4, type: open}
  - {from: h6_4, to: x6_5, type: open, costs: {crowding: 1.1}}
  - {from: x6_5, to: h6_5, type: open}
  - {from: h6_5, to: x6_6, type: open}
  - {from: x6_6, to: h6_6, type: open, costs: {crowding: 0.8}}
  - {from: h6_6, to: x6_7, type: open}
  - {from: x7_0, to: h7_0, type: open}
  - {from: h7_0, to: x7_1, type: open}
  - {from: x7_1, to: h7_1a, type: open}
  - {from: h7_1a, to: h7_1b, type: open}
  - {from: h7_1b, to: x7_2, type: open}
  - {from: x7_2, to: h7_2, type: open}
  - {from: h7_2, to: x7_3, type: open}
  - {from: x7_3, to: h7_3, type: open}
  - {from: h7_3, to: x7_4, type: open}
  - {from: x7_5, to: h7_5a, type: open}
  - {from: h7_5a, to: h7_5b, type: open}
  - {from: h7_5b, to: x7_6, type: open}
  - {from: x7_6, to: h7_6, type: open}
  - {from: h7_6, to: x7_7, type: open}
  - {from: x0_0, to: v0_0, type: open}
  - {from: v0_0, to: x1_0, type: open}
  - {from: x0_1, to: v0_1, type: open}
  - {from: v0_1, to: x1_1, type: open}
  - {from: x0_2, to: v0_2a, type: open, costs: {crowding: 1.0}}
  - {from: v0_2a, to: v0_2b, type: open, costs: {crowding: 1.5}}
  - {from: v0_2b, to: x1_2, type: open}
  - {from: x0_3, to: v0_3, type: open, costs: {crowding: 1.2}}
  - {from: v0_3, to: x1_3, type: open}
  - {from: x0_4, to: v0_4, type: open}
  - {from: v0_4, to: x1_4, type: open}
  - {from: x0_6, to: v0_6, type: open}
  - {from: v0_6, to: x1_6, type: open}
  - {from: x1_1, to: v1_1a, type: open}
  - {from: v1_1a, to: v1_1b, type: open}
  - {from: v1_1b, to: x2_1, type: open}
  - {from: x1_3, to: v1_3, type: open}
  - {from: v1_3, to: x2_3, type: open, costs: {crowding: 1.9}}
  - {from: x1_5, to: v1_5, type: open}
  - {from: v1_5, to: x2_5, type: open}
  - {from: x1_7, to: v1_7a, type: open}
  - {from: v1_7a, to: v1_7b, type: open}
  - {from: v1_7b, to: x2_7, type: open}
  - {from: x2_1, to: v2_1a, type: open}
  - {from: v2_1a, to: v2_1b, type: open}
  - {from: v2_1b, to: x3_1, type: open}
  - {from: x2_2, to: v2_2a, type: open, costs: {crowding: 1.1}}
  - {from: v2_2a, to: v2_2b, type: open}
  - {from: v2_2b, to: x3_2, type: open}
  - {from: x2_3, to: v2_3, type: open}
  - {from: v2_3, to: x3_3, type: open}
  - {from: x2_4, to: v2_4, type: open, costs: {crowding: 2.3}}
  - {from: v2_4, to: x3_4, type: open, costs: {crowding: 1.6}}
  - {from: x2_6, to: v2_6, type: open}
  - {from: v2_6, to: x3_6, type: open, costs: {crowding: 2.6}}
  - {from: x2_7, to: v2_7a, type: open, costs: {crowding: 2.9}}
  - {from: v2_7a, to: v2_7b, type: open}
  - {from: v2_7b, to: x3_7, type: open}
  - {from: x3_1, to: v3_1, type: open}
  - {from: v3_1, to: x4_1, type: open}
  - {from: x3_2, to: v3_2, type: open, costs: {crowding: 1.0}}
  - {from: v3_2, to: x4_2, type: open}
  - {from: x3_3, to: v3_3a, type: open}
  - {from: v3_3a, to: v3_3b, type: open}
  - {from: v3_3b, to: x4_3, type: open}
  - {from: x3_4, to: v3_4, type: open, costs: {crowding: 1.2}}
  - {from: v3_4, to: x4_4, type: open}
  - {from: x3_6, to: v3_6, type: open}
  - {from: v3_6, to: x4_6, type: open}
  - {from: x4_1, to: v4_1, type: open}
  - {from: v4_1, to: x5_1, type: open}
  - {from: x4_2, to: v4_2, type: open}
  - {from: v4_2, to: x5_2, type: open}
  - {from: x4_3, to: v4_3, type: open}
  - {from: v4_3, to: x5_3, type: open, costs: {crowding: 0.8}}
  - {from: x4_4, to: v4_4, type: open}
  - {from: v4_4, to: x5_4, type: open}
  - {from: x4_6, to: v4_6a, type: open}
  - {from: v4_6a, to: v4_6b, type: open, costs: {crowding: 1.5}}
  - {from: v4_6b, to: x5_6, type: open}
  - {from: x4_7, to: v4_7, type: open}
  - {from: v4_7, to: x5_7, type: open}
  - {from: x5_0, to: v5_0, type: open}
  - {from: v5_0, to: x6_0, type: open}
  - {from: x5_2, to: v5_2, type: open}
  - {from: v5_2, to: x6_2, type: open}
  - {from: x5_3, to: v5_3, type: open}
  - {from: v5_3, to: x6_3, type: open, costs: {crowding: 1.6}}
  - {from: x5_4, to: v5_4, type: open}
  - {from: v5_4, to: x6_4, type: open}
  - {from: x5_7, to: v5_7a, type: open}
  - {from: v5_7a, to: v5_7b, type: open, costs: {crowding: 2.2}}
  - {from: v5_7b, to: x6_7, type: open}
  - {from: x6_1, to: v6_1a, type: open}
  - {from: v6_1a, to: v6_1b, type: open}
  - {from: v6_1b, to: x7_1, type: open}
  - {from: x6_2, to: v6_2, type: open}
  - {from: v6_2, to: x7_2, type: open}
  - {from: x6_3, to: v6_3, type: open}
  - {from: v6_3, to: x7_3, type: open}
  - {from: x6_4, to: v6_4, type: open}
  - {from: v6_4, to: x7_4, type: open}
  - {from: x6_5, to: v6_5a, type: open}
  - {from: v6_5a, to: v6_5b, type: open}
  - {from: v6_5b, to: x7_5, type: open}
  - {from: x6_6, to: v6_6, type: open}
  - {from: v6_6, to: x7_6, type: open}
  - {from: x6_7, to: v6_7, type: open, costs: {crowding: 0.7}}
  - {from: v6_7, to: x7_7, type: open}
  - {from: h1_6a, to: hall1_6, type: open, costs: {crowding: 2.5}}
  - {from: h1_6b, to: hall1_6, type: open}
  - {from: h2_6a, to: hall1_6, type: open}
  - {from: h2_6b, to: hall1_6, type: open, costs: {crowding: 0.9}}
  - {from: v1_7a, to: hall1_6, type: open}
  - {from: v1_7b, to: hall1_6, type: open}
  - {from: h4_1a, to: hall4_1, type: open}
  - {from: h4_1b, to: hall4_1, type: open}
  - {from: h5_1, to: hall4_1, type: open}
  - {from: v4_1, to: hall4_1, type: open}
  - {from: v4_2, to: hall4_1, type: open}
  - {from: h6_6, to: hall6_6, type: open}
  - {from: h7_6, to: hall6_6, type: open}
  - {from: v6_6, to: hall6_6, type: open, costs: {crowding: 0.6}}
  - {from: v6_7, to: hall6_6, type: open}
  - {from: h0_0a, to: r0_0_0, type: door, width: 1.0}
  - {from: v0_0, to: r0_0_0, type: door, width: 1.0}
  - {from: v0_0, to: r0_0_2, type: door, width: 1.0}
  - {from: h1_0b, to: r0_0_3, type: door, width: 1.2}
  - {from: h0_1, to: r0_1_0, type: door, width: 1.0}
  - {from: v0_1, to: r0_1_0, type: door, width: 1.0}
  - {from: h0_1, to: r0_1_1, type: door, width: 0.9}
  - {from: v0_2b, to: r0_2_2, type: door, width: 0.9}
  - {from: v0_3, to: r0_3_0, type: door, width: 1.0}
  - {from: h1_3, to: r0_3_2, type: door, width: 0.9}
  - {from: v0_3, to: r0_3_2, type: door, width: 1.0}
  - {from: v0_4, to: r0_4_2, type: door, width: 0.9}
  - {from: h0_5, to: r0_5_0, type: door, width: 1.2}
  - {from: v0_6, to: r0_5_1, type: door, width: 1.0}
  - {from: h1_5a, to: r0_5_2, type: door, width: 1.2}
  - {from: h1_5b, to: r0_5_3, type: door, width: 1.0}
  - {from: v0_6, to: r0_5_3, type: door, width: 1.0}
  - {from: h0_6, to: r0_6_0, type: door, width: 1.0}
  - {from: v0_6, to: r0_6_0, type: door, width: 1.2}
  - {from: v0_6, to: r0_6_2, type: door, width: 1.0}
  - {from: h1_6b, to: r0_6_3, type: door, width: 0.9}
  - {from: h1_0a, to: r1_0_0, type: door, width: 1.0}
  - {from: h2_0a, to: r1_0_2, type: door, width: 1.0}
  - {from: h2_0b, to: r1_0_3, type: door, width: 0.9}
  - {from: v1_1b, to: r1_0_3, type: door, width: 1.0}
  - {from: h2_2a, to: r1_2_2, type: door, width: 0.9}
  - {from: h1_5a, to: r1_5_0, type: door, width: 1.0}
  - {from: h1_5b, to: r1_5_1, type: door, width: 0.9}
  - {from: h2_5, to: r1_5_3, type: door, width: 1.2}
  - {from: h2_0a, to: r2_0_0, type: door, width: 1.2}
  - {from: v2_1a, to: r2_0_1, type: door, width: 0.9}
  - {from: v2_1b, to: r2_0_3, type: door, width: 1.2}
  - {from: v2_2a, to: r2_1_1, type: door, width: 1.2}
  - {from: h3_1a, to: r2_1_2, type: door, width: 1.2}
  - {from: v2_1b, to: r2_1_2, type: door, width: 1.2}
  - {from: v2_2a, to: r2_2_0, type: door, width: 1.2}
  - {from: v2_3, to: r2_2_1, type: door, width: 0.9}
  - {from: v2_2b, to: r2_2_2, type: door, width: 1.2}
  - {from: h3_2b, to: r2_2_3, type: door, width: 0.9}
  - {from: v2_3, to: r2_2_3, type: door, width: 1.0}
  - {from: h2_3, to: r2_3_0, type: door, width: 1.2}
  - {from: v2_4, to: r2_3_1, type: door, width: 1.2}
  - {from: v2_3, to: r2_3_2, type: door, width: 1.2}
  - {from: h3_3, to: r2_3_3, type: door, width: 1.2}
  - {from: v2_4, to: r2_3_3, type: door, width: 1.0}
  - {from: v2_4, to: r2_4_0, type: door, width: 0.9}
  - {from: v2_4, to: r2_4_2, type: door, width: 0.9}
  - {from: h3_4, to: r2_4_3, type: door, width: 1.0}
  - {from: h2_5, to: r2_5_1, type: door, width: 1.2}
  - {from: v2_6, to: r2_5_1, type: door, width: 1.0}
  - {from: v2_6, to: r2_5_3, type: door, width: 1.0}
  - {from: h3_6, to: r2_6_2, type: door, width: 1.0}
  - {from: h3_0, to: r3_0_0, type: door, width: 1.0}
  - {from: h3_0, to: r3_0_1, type: door, width: 0.9}
  - {from: v3_1, to: r3_0_1, type: door, width: 1.0}
  - {from: h4_0a, to: r3_0_2, type: door, width: 1.0}
  - {from: h4_0b, to: r3_0_3, type: door, width: 0.9}
  - {from: v3_1, to: r3_0_3, type: door, width: 0.9}
  - {from: h3_1a, to: r3_1_0, type: door, width: 1.2}
  - {from: h3_1b, to: r3_1_1, type: door, width: 1.0}
  - {from: v3_2, to: r3_1_1, type: door, width: 0.9}
  - {from: v3_1, to: r3_1_2, type: door, width: 0.9}
  - {from: v3_2, to: r3_1_3, type: door, width: 0.9}
  - {from: h3_2a, to: r3_2_0, type: door, width: 1.0}
  - {from: v3_2, to: r3_2_0, type: door, width: 1.2}
  - {from: h3_2b, to: r3_2_1, type: door, width: 1.0}
  - {from: v3_2, to: r3_2_2, type: door, width: 0.9}
  - {from: v3_3b, to: r3_2_3, type: door, width: 1.2}
  - {from: h3_3, to: r3_3_1, type: door, width: 1.2}
  - {from: v3_4, to: r3_3_1, type: door, width: 0.9}
  - {from: h4_3a, to: r3_3_2, type: door, width: 1.0}
  - {from: h4_3b, to: r3_3_3, type: door, width: 0.9}
  - {from: v3_4, to: r3_3_3, type: door, width: 1.0}
  - {from: h3_4, to: r3_4_0, type: door, width: 0.9}
  - {from: h3_4, to: r3_4_1, type: door, width: 0.9}
  - {from: h4_4, to: r3_4_2, type: door, width: 1.2}
  - {from: v3_4, to: r3_4_2, type: door, width: 0.9}
  - {from: h4_4, to: r3_4_3, type: door, width: 1.2}
  - {from: v3_6, to: r3_5_3, type: door, width: 1.0}
  - {from: h3_6, to: r3_6_0, type: door, width: 1.0}
  - {from: v3_6, to: r3_6_0, type: door, width: 1.0}
  - {from: h3_6, to: r3_6_1, type: door, width: 1.2}
  - {from: h4_6, to: r3_6_3, type: door, width: 1.0}
  - {from: h4_0a, to: r4_0_0, type: door, width: 0.9}
  - {from: v4_1, to: r4_0_1, type: door, width: 1.2}
  - {from: h5_0, to: r4_0_3, type: door, width: 1.0}
  - {from: v4_1, to: r4_0_3, type: door, width: 1.2}
  - {from: v4_3, to: r4_2_1, type: door, width: 1.0}
  - {from: h5_2, to: r4_2_2, type: door, width: 1.0}
  - {from: h5_2, to: r4_2_3, type: door, width: 1.0}
  - {from: v4_4, to: r4_3_1, type: door, width: 0.9}
  - {from: h4_4, to: r4_4_0, type: door, width: 1.2}
  - {from: h4_4, to: r4_4_1, type: door, width: 1.2}
  - {from: h5_4a, to: r4_4_2, type: door, width: 1.2}
  - {from: v4_4, to: r4_4_2, type: door, width: 0.9}
  - {from: v4_6a, to: r4_5_1, type: door, width: 0.9}
  - {from: h5_5, to: r4_5_2, type: door, width: 1.0}
  - {from: v4_6b, to: r4_5_3, type: door, width: 1.2}
  - {from: h4_6, to: r4_6_0, type: door, width: 1.0}
  - {from: h4_6, to: r4_6_1, type: door, width: 0.9}
  - {from: v4_6b, to: r4_6_2, type: door, width: 0.9}
  - {from: v4_7, to: r4_6_3, type: door, width: 1.2}
  - {from: v5_0, to: r5_0_0, type: door, width: 1.0}
  - {from: h5_0, to: r5_0_1, type: door, width: 1.0}
  - {from: h6_0, to: r5_0_3, type: door, width: 1.0}
  - {from: v5_2, to: r5_1_1, type: door, width: 1.0}
  - {from: h6_1a, to: r5_1_2, type: door, width: 1.2}
  - {from: h5_2, to: r5_2_0, type: door, width: 1.0}
  - {from: v5_3, to: r5_2_1, type: door, width: 0.9}
  - {from: v5_2, to: r5_2_2, type: door, width: 1.0}
  - {from: v5_3, to: r5_3_0, type: door, width: 1.0}
  - {from: v5_4, to: r5_3_1, type: door, width: 1.2}
  - {from: h6_3a, to: r5_3_2, type: door, width: 1.2}
  - {from: v5_3, to: r5_3_2, type: door, width: 1.0}
  - {from: v5_4, to: r5_3_3, type: door, width: 0.9}
  - {from: h5_4a, to: r5_4_0, type: door, width: 1.0}
  - {from: h5_4b, to: r5_4_1, type: door, width: 0.9}
  - {from: h6_4, to: r5_4_2, type: door, width: 0.9}
  - {from: v5_4, to: r5_4_2, type: door, width: 0.9}
  - {from: h6_4, to: r5_4_3, type: door, width: 1.0}
  - {from: h6_5, to: r5_5_3, type: door, width: 0.9}
  - {from: h5_6, to: r5_6_0, type: door, width: 1.2}
  - {from: h5_6, to: r5_6_1, type: door, width: 1.0}
  - {from: h6_6, to: r5_6_3, type: door, width: 0.9}
  - {from: v6_1a, to: r6_0_1, type: door, width: 1.0}
  - {from: h7_0, to: r6_0_2, type: door, width: 0.9}
  - {from: v6_1a, to: r6_1_0, type: door, width: 1.0}
  - {from: h7_1a, to: r6_1_2, type: door, width: 1.2}
  - {from: h6_2b, to: r6_2_1, type: door, width: 1.2}
  - {from: h7_2, to: r6_2_2, type: door, width: 1.0}
  - {from: v6_3, to: r6_2_3, type: door, width: 1.0}
  - {from: h6_3a, to: r6_3_0, type: door, width: 1.0}
  - {from: v6_3, to: r6_3_0, type: door, width: 1.2}
  - {from: v6_4, to: r6_3_1, type: door, width: 0.9}
  - {from: h7_3, to: r6_3_2, type: door, width: 1.2}
  - {from: v6_4, to: r6_3_3, type: door, width: 0.9}
  - {from: v6_4, to: r6_4_0, type: door, width: 0.9}
  - {from: h6_4, to: r6_4_1, type: door, width: 1.0}
  - {from: v6_5b, to: r6_4_3, type: door, width: 0.9}
  - {from: v6_5a, to: r6_5_0, type: door, width: 1.2}
  - {from: h6_5, to: r6_5_1, type: door, width: 1.2}
  - {from: v6_6, to: r6_5_1, type: door, width: 1.2}
  - {from: r0_0_2, to: r0_0_3, type: door, width: 0.9}
  - {from: r1_5_1, to: r1_5_3, type: door, width: 0.9}
  - {from: r2_0_0, to: r2_0_1, type: door, width: 0.9}
  - {from: r2_3_0, to: r2_3_2, type: door, width: 0.9}
  - {from: r2_4_0, to: r2_4_2, type: door, width: 0.9}
  - {from: r3_0_0, to: r3_0_1, type: door, width: 0.9}
  - {from: r3_1_1, to: r3_1_3, type: door, width: 0.9}
  - {from: r3_6_0, to: r3_6_1, type: door, width: 0.9}
  - {from: r3_6_1, to: r3_6_3, type: door, width: 0.9}
  - {from: r4_0_0, to: r4_0_1, type: door, width: 0.9}
  - {from: r4_5_1, to: r4_5_3, type: door, width: 0.9}
  - {from: r4_6_1, to: r4_6_3, type: door, width: 0.9}
  - {from: r5_2_0, to: r5_2_1, type: door, width: 0.9}
  - {from: r6_1_0, to: r6_1_2, type: door, width: 0.9}
  - {from: r6_2_2, to: r6_2_3, type: door, width: 0.9}
