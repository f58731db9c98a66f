name: random_30032
description: seeded random scenario, 3 obstacles
start:
- 1.24
- 4.96
- 0.5
goal:
- 0.73
- -4.98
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
  - 1.16
  - 2.21
  - 0.39
  size:
  - 0.78
  - 0.78
  - 0.78
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.03
  - -5.09
  - 0.48
  size:
  - 0.96
  - 0.96
  - 0.96
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.92
  - 3.7
  - 0.345
  size:
  - 0.69
  - 0.69
  - 0.69
seed: 30032
