name: random_30027
description: seeded random scenario, 3 obstacles
start:
- 1.25
- 5.37
- 0.5
goal:
- -1.71
- -2.75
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
  - -1.04
  - 2.22
  - 0.415
  size:
  - 0.83
  - 0.83
  - 0.83
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.02
  - 5.19
  - 0.48
  size:
  - 0.96
  - 0.96
  - 0.96
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.24
  - -3.88
  - 0.56
  size:
  - 1.12
  - 1.12
  - 1.12
seed: 30027
