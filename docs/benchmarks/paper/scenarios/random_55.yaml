name: random_10059
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.68
- 6.06
- 0.5
goal:
- -1.72
- -4.55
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
  - 2.39
  - -0.54
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.07
  - 2.14
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10059
