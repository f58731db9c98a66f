name: random_10027
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.23
- 2.96
- 0.5
goal:
- 1.4
- -6.56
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
  - -2.29
  - 3.95
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.03
  - 1.75
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10027
