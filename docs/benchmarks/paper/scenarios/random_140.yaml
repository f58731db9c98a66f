name: random_10154
description: 'seeded random scenario, 3 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10153..10153 skipped: no path)'
start:
- 0.75
- 2.06
- 0.5
goal:
- -0.22
- -6.14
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
  - -0.37
  - -1.56
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.86
  - -2.65
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.76
  - 5.4
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10154
