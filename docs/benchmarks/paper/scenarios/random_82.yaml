name: random_10087
description: 'seeded random scenario, 2 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10086..10086 skipped: no path)'
start:
- -0.12
- 6.26
- 0.5
goal:
- 2.15
- -5.89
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
  - -0.81
  - 3.13
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.38
  - -5.02
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10087
