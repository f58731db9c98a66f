name: random_10014
description: 'seeded random scenario, 3 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.31
- 4.25
- 0.5
goal:
- -0.29
- -6.93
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
  - 1.85
  - -1.59
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.46
  - 0.65
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.77
  - -1.47
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10014
