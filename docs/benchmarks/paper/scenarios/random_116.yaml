name: random_10126
description: 'seeded random scenario, 5 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- -1.54
- 4.98
- 0.5
goal:
- -2.53
- -5.23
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
  - 1.89
  - -0.29
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.31
  - 2.34
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.08
  - 1.87
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.65
  - 1.48
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.62
  - -0.91
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10126
