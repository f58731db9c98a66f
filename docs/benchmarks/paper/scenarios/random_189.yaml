name: random_10209
description: 'seeded random scenario, 4 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -0.87
- 6.07
- 0.5
goal:
- 2.55
- -6.27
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
  - 2.41
  - 0.47
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.92
  - -0.68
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
  - 2.54
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.99
  - 0.72
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10209
