name: random_10217
description: 'seeded random scenario, 3 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.1
- 6.85
- 0.5
goal:
- -1.78
- -5.08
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
  - -1.08
  - 2.56
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.53
  - -0.15
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.3
  - -5.39
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10217
