name: random_10116
description: 'seeded random scenario, 5 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.2
- 5.67
- 0.5
goal:
- 0.59
- -2.29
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
  - -0.32
  - 0.53
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.19
  - -2.28
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.46
  - -3.12
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -2.4
  - 2.29
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - 0.45
  - 4.11
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10116
