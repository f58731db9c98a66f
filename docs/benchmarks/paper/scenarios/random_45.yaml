name: random_10049
description: 'seeded random scenario, 3 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10048..10048 skipped: no path)'
start:
- -0.29
- 6.62
- 0.5
goal:
- -2.47
- -2.06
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
  - 0.56
  - 3.83
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.87
  - 1.39
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.11
  - -4.13
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10049
