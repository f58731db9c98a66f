name: random_10047
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.1
- 6.17
- 0.5
goal:
- -0.03
- -5.0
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
  - -2.18
  - -2.98
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.75
  - 1.39
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10047
