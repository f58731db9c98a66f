name: random_10003
description: 'seeded random scenario, 4 obstacles; solvable: the visibility-graph
  planner found a path at clearance 0.7 m (seeds 10002..10002 skipped: no path)'
start:
- -0.24
- 6.93
- 0.5
goal:
- -1.72
- -6.33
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
  - 1.19
  - 5.48
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.27
  - 0.7
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.94
  - -1.61
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.42
  - -4.76
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
seed: 10003
