name: random_30037
description: seeded random scenario, 5 obstacles
start:
- 2.29
- 6.76
- 0.5
goal:
- 1.19
- -2.97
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
  - -1.5
  - 5.35
  - 0.43
  size:
  - 0.86
  - 0.86
  - 0.86
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.11
  - -4.94
  - 0.435
  size:
  - 0.87
  - 0.87
  - 0.87
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.87
  - -2.65
  - 0.56
  size:
  - 1.12
  - 1.12
  - 1.12
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.73
  - -0.12
  - 0.525
  size:
  - 1.05
  - 1.05
  - 1.05
- id: o5
  label: box
  confidence: 1.0
  center:
  - 2.24
  - -1.96
  - 0.395
  size:
  - 0.79
  - 0.79
  - 0.79
seed: 30037
