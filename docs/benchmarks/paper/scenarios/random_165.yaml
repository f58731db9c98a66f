name: random_10182
description: 'seeded random scenario, 5 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.23
- 6.92
- 0.5
goal:
- -1.0
- -4.94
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
  - 1.77
  - 4.67
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.15
  - -3.2
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.44
  - 5.12
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.95
  - 2.84
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -0.93
  - 0.61
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10182
