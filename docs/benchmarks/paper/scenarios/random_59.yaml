name: random_10063
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.73
- 4.7
- 0.5
goal:
- 1.55
- -3.33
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
  - -1.92
  - -0.96
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.48
  - 2.76
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10063
