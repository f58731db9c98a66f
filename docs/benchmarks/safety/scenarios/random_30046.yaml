name: random_30046
description: seeded random scenario, 6 obstacles
start:
- 1.51
- 6.17
- 0.5
goal:
- 0.08
- -4.92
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
  - -1.87
  - -4.37
  - 0.345
  size:
  - 0.69
  - 0.69
  - 0.69
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.28
  - 3.41
  - 0.38
  size:
  - 0.76
  - 0.76
  - 0.76
- id: o3
  label: box
  confidence: 1.0
  center:
  - 2.4
  - -0.72
  - 0.465
  size:
  - 0.93
  - 0.93
  - 0.93
- id: o4
  label: box
  confidence: 1.0
  center:
  - 2.0
  - 3.56
  - 0.32
  size:
  - 0.64
  - 0.64
  - 0.64
- id: o5
  label: box
  confidence: 1.0
  center:
  - -0.63
  - 2.11
  - 0.57
  size:
  - 1.14
  - 1.14
  - 1.14
- id: o6
  label: box
  confidence: 1.0
  center:
  - 2.5
  - 5.15
  - 0.265
  size:
  - 0.53
  - 0.53
  - 0.53
seed: 30046
