name: random_10103
description: 'seeded random scenario, 5 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.19
- 6.65
- 0.5
goal:
- -0.91
- -6.68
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
  - -0.92
  - 5.23
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.62
  - -1.21
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.89
  - 2.9
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 2.22
  - -5.35
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.22
  - 0.3
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10103
