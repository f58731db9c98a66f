name: random_10068
description: 'seeded random scenario, 8 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 0.63
- 7.05
- 0.5
goal:
- -0.49
- -5.34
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
  - -0.32
  - 1.77
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.78
  - 1.88
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.88
  - 3.93
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.79
  - -1.81
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.16
  - -0.54
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 0.46
  - -2.98
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - 0.72
  - 4.38
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o8
  label: box
  confidence: 1.0
  center:
  - -2.41
  - -0.34
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10068
