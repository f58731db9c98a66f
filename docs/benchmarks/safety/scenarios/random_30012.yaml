name: random_30012
description: seeded random scenario, 4 obstacles
start:
- -2.0
- 7.21
- 0.5
goal:
- 1.78
- -5.88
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
  - -1.47
  - 0.07
  - 0.565
  size:
  - 1.13
  - 1.13
  - 1.13
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.76
  - 1.4
  - 0.315
  size:
  - 0.63
  - 0.63
  - 0.63
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.51
  - -1.26
  - 0.475
  size:
  - 0.95
  - 0.95
  - 0.95
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.46
  - 2.75
  - 0.465
  size:
  - 0.93
  - 0.93
  - 0.93
seed: 30012
