name: random_10144
description: 'seeded random scenario, 3 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10143..10143 skipped: no path)'
start:
- -0.31
- 6.4
- 0.5
goal:
- 0.78
- -2.53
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
  - 1.24
  - 2.62
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.15
  - -5.05
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.72
  - -0.65
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10144
