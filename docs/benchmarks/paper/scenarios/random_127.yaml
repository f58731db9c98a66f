name: random_10138
description: 'seeded random scenario, 8 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.89
- 5.4
- 0.5
goal:
- -2.7
- -5.45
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
  - -0.33
  - 5.16
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.27
  - 3.62
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 2.1
  - -5.05
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.17
  - -2.99
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -2.29
  - 1.15
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 0.64
  - -4.29
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - -1.36
  - -5.39
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o8
  label: box
  confidence: 1.0
  center:
  - -1.81
  - 3.51
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10138
