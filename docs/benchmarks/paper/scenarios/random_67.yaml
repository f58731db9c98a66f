name: random_10071
description: 'seeded random scenario, 6 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 1.34
- 5.88
- 0.5
goal:
- 2.31
- -2.82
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
  - 0.9
  - -2.97
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.35
  - 4.08
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.86
  - -1.6
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.76
  - -1.8
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - 0.67
  - 1.48
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 2.25
  - 1.93
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10071
