name: random_10088
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.62
- 4.2
- 0.5
goal:
- 2.16
- -3.62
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
  - -0.5
  - -3.7
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.92
  - 0.59
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10088
