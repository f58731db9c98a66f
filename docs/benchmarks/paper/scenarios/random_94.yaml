name: random_10102
description: 'seeded random scenario, 8 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10101..10101 skipped: no path)'
start:
- -0.08
- 2.1
- 0.5
goal:
- -2.0
- -6.31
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
  - 0.53
  - -1.71
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.34
  - 4.05
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.65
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
  - -1.98
  - -0.59
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o5
  label: box
  confidence: 1.0
  center:
  - 0.9
  - -4.86
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o6
  label: box
  confidence: 1.0
  center:
  - 0.42
  - 4.45
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o7
  label: box
  confidence: 1.0
  center:
  - 2.06
  - -3.06
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o8
  label: box
  confidence: 1.0
  center:
  - 1.19
  - -0.2
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10102
