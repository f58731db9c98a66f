name: random_10167
description: 'seeded random scenario, 7 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m'
start:
- 2.08
- 2.66
- 0.5
goal:
- -0.58
- -7.49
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
  - 1.57
  - -0.41
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.33
  - -0.85
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.41
  - -5.38
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.41
  - 0.95
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - 1.9
  - -3.22
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 0.86
  - 2.79
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - -1.65
  - -2.95
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10167
