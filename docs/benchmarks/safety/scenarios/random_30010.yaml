name: random_30010
description: seeded random scenario, 3 obstacles
start:
- 2.51
- 7.28
- 0.5
goal:
- 0.32
- -5.26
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
  - 1.48
  - 0.67
  - 0.59
  size:
  - 1.18
  - 1.18
  - 1.18
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.24
  - 3.77
  - 0.57
  size:
  - 1.14
  - 1.14
  - 1.14
- id: o3
  label: box
  confidence: 1.0
  center:
  - -2.55
  - 4.11
  - 0.385
  size:
  - 0.77
  - 0.77
  - 0.77
seed: 30010
