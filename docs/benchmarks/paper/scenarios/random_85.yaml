name: random_10091
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10090..10090 skipped: no path)'
start:
- -1.98
- 5.24
- 0.5
goal:
- 1.26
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
  - -2.03
  - 3.63
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.26
  - 3.04
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10091
