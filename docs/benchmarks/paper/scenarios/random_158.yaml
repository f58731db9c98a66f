name: random_10175
description: 'seeded random scenario, 3 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 2.22
- 5.84
- 0.5
goal:
- 2.46
- -5.88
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
  - 2.37
  - -1.07
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.33
  - -4.88
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 2.3
  - 4.09
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10175
