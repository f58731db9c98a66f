name: random_10174
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10173..10173 skipped: no path)'
start:
- 2.14
- 6.79
- 0.5
goal:
- 0.93
- -6.62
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
  - 2.15
  - -3.24
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.23
  - 0.1
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10174
