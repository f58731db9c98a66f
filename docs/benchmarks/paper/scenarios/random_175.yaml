name: random_10192
description: 'seeded random scenario, 6 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.4
- 7.07
- 0.5
goal:
- -1.06
- -2.8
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
  - -1.34
  - 5.41
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.61
  - 1.87
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.05
  - 1.15
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.35
  - -5.31
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.31
  - 2.66
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 0.92
  - 4.19
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10192
