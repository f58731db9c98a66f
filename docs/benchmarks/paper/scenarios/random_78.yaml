name: random_10082
description: 'seeded random scenario, 3 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 1.96
- 3.85
- 0.5
goal:
- -1.52
- -7.39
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
  - 0.25
  - 0.03
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.47
  - 1.75
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.44
  - -4.13
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10082
