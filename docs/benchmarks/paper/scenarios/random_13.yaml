name: random_10015
description: 'seeded random scenario, 8 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.75
- 3.63
- 0.5
goal:
- 1.11
- -6.6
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
  - -0.96
  - -3.11
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.83
  - -4.93
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.06
  - -0.79
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.7
  - 0.24
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - 1.54
  - 1.61
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.55
  - -4.65
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - 1.72
  - -1.86
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o8
  label: box
  confidence: 1.0
  center:
  - 1.88
  - 3.37
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10015
