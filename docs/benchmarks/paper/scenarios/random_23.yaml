name: random_10026
description: 'seeded random scenario, 6 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.83
- 6.5
- 0.5
goal:
- -2.34
- -5.73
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
  - -2.19
  - 3.94
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.2
  - 2.27
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -2.45
  - 0.17
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 2.28
  - -1.88
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.42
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
  - 0.05
  - 4.65
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10026
