name: random_10012
description: 'seeded random scenario, 5 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.01
- 7.36
- 0.5
goal:
- -1.3
- -7.47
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
  - -1.5
  - 3.87
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.98
  - -2.95
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 0.56
  - -2.07
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.44
  - 2.77
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -2.35
  - -1.53
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10012
