name: random_10214
description: 'seeded random scenario, 4 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.84
- 5.16
- 0.5
goal:
- -1.99
- -6.54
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
  - -0.38
  - 3.67
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.19
  - 0.92
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -2.31
  - 2.91
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.92
  - -5.4
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10214
