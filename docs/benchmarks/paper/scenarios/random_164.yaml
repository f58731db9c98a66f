name: random_10181
description: 'seeded random scenario, 7 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 2.46
- 5.09
- 0.5
goal:
- 1.02
- -4.71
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
  - 1.74
  - -2.18
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.28
  - 0.2
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.9
  - 1.56
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.13
  - -3.38
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.63
  - 4.6
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.07
  - 3.53
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - 0.19
  - -0.01
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10181
