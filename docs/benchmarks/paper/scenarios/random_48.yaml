name: random_10052
description: 'seeded random scenario, 4 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.16
- 6.45
- 0.5
goal:
- -2.31
- -7.48
- 0.5
bounds:
  x:
  - -3.0
  - 3.0
  y:
  - -8.0
  - 8.0
  z:
  - 0.0
  - 3.0
obstacles:
- id: o1
  label: box
  confidence: 1.0
  center:
  - -0.46
  - 0.71
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.4
  - -3.87
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.36
  - -2.45
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -2.33
  - 1.0
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10052
