name: random_10205
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10204..10204 skipped: no path)'
start:
- -1.19
- 7.47
- 0.5
goal:
- 2.19
- -3.8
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
  - 1.94
  - -1.51
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.13
  - -2.86
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10205
