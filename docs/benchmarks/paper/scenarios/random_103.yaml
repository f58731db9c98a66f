name: random_10113
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.9
- 4.58
- 0.5
goal:
- -1.44
- -4.36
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
  - -2.19
  - -1.61
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.28
  - -2.79
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10113
