name: random_10121
description: 'seeded random scenario, 4 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 2.19
- 6.96
- 0.5
goal:
- 0.91
- -5.38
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
  - 2.45
  - 0.38
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.64
  - 4.13
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.08
  - -0.51
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.47
  - 0.89
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10121
