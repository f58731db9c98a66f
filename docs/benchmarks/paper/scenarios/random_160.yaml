name: random_10177
description: 'seeded random scenario, 6 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 2.48
- 5.07
- 0.5
goal:
- -0.63
- -2.66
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
  - 0.6
  - -4.27
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.39
  - -1.46
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.05
  - -2.67
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.12
  - 4.84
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
  - 1.58
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - -0.29
  - 2.34
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10177
