name: random_10161
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 2.7
- 3.5
- 0.5
goal:
- 0.75
- -6.0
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
  - -2.48
  - 2.33
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.47
  - 4.26
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10161
