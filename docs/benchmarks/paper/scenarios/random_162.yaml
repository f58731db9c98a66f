name: random_10179
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -2.38
- 2.85
- 0.5
goal:
- -0.61
- -7.09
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
  - 0.87
  - -0.15
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.29
  - 4.29
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10179
