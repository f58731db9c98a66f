name: random_10096
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10095..10095 skipped: no path)'
start:
- 0.16
- 7.45
- 0.5
goal:
- -2.07
- -2.31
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
  - -2.36
  - 1.92
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.38
  - 4.92
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10096
