name: random_10094
description: 'seeded random scenario, 7 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -0.26
- 7.17
- 0.5
goal:
- -0.38
- -2.35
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
  - -1.37
  - 2.31
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.91
  - 5.22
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
  - 4.99
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.26
  - 0.35
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - 0.82
  - -1.35
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.96
  - -4.39
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - -2.42
  - 4.23
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10094
