name: random_30018
description: seeded random scenario, 8 obstacles
start:
- 1.75
- 5.47
- 0.5
goal:
- 0.39
- -2.96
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
  - -0.92
  - 3.29
  - 0.345
  size:
  - 0.69
  - 0.69
  - 0.69
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.33
  - -2.77
  - 0.405
  size:
  - 0.81
  - 0.81
  - 0.81
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.93
  - 3.83
  - 0.36
  size:
  - 0.72
  - 0.72
  - 0.72
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.12
  - -0.23
  - 0.425
  size:
  - 0.85
  - 0.85
  - 0.85
- id: o5
  label: box
  confidence: 1.0
  center:
  - -2.68
  - -3.82
  - 0.29
  size:
  - 0.58
  - 0.58
  - 0.58
- id: o6
  label: box
  confidence: 1.0
  center:
  - -1.39
  - -0.18
  - 0.4
  size:
  - 0.8
  - 0.8
  - 0.8
- id: o7
  label: box
  confidence: 1.0
  center:
  - -2.23
  - 4.82
  - 0.325
  size:
  - 0.65
  - 0.65
  - 0.65
- id: o8
  label: box
  confidence: 1.0
  center:
  - -0.77
  - 1.29
  - 0.365
  size:
  - 0.73
  - 0.73
  - 0.73
seed: 30018
