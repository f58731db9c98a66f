name: random_10032
description: 'seeded random scenario, 7 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -2.06
- 4.99
- 0.5
goal:
- -0.97
- -6.08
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
  - -2.32
  - -0.79
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.48
  - -1.32
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.56
  - 5.21
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -2.45
  - 1.17
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -2.22
  - 3.7
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - -0.63
  - -4.21
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - -0.02
  - 3.48
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10032
