name: random_10201
description: 'seeded random scenario, 3 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10200..10200 skipped: no path)'
start:
- 0.46
- 3.44
- 0.5
goal:
- -1.84
- -4.86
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
  - -1.11
  - -1.12
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.36
  - -3.03
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.94
  - 0.36
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10201
