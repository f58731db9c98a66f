name: random_10036
description: 'seeded random scenario, 6 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.1
- 6.49
- 0.5
goal:
- 1.56
- -3.59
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
  - -0.05
  - -1.55
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.18
  - 0.23
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.33
  - 4.42
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.13
  - -4.78
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -0.26
  - 0.32
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - -1.66
  - -2.1
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10036
