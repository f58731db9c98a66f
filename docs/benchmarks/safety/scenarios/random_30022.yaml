name: random_30022
description: seeded random scenario, 3 obstacles
start:
- 1.31
- 4.55
- 0.5
goal:
- -1.89
- -5.39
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
  - -1.73
  - 1.15
  - 0.53
  size:
  - 1.06
  - 1.06
  - 1.06
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.18
  - -0.83
  - 0.32
  size:
  - 0.64
  - 0.64
  - 0.64
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.18
  - -0.5
  - 0.59
  size:
  - 1.18
  - 1.18
  - 1.18
seed: 30022
