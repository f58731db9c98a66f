name: random_10137
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10136..10136 skipped: no path)'
start:
- 0.24
- 2.51
- 0.5
goal:
- -0.75
- -6.15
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
  - 0.31
  - -3.44
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.74
  - -0.6
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10137
