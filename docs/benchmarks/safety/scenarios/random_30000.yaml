name: random_30000
description: seeded random scenario, 8 obstacles
start:
- -0.62
- 6.41
- 0.5
goal:
- 2.18
- -7.38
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
  - -1.95
  - -1.19
  - 0.465
  size:
  - 0.93
  - 0.93
  - 0.93
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.56
  - 1.46
  - 0.31
  size:
  - 0.62
  - 0.62
  - 0.62
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.82
  - -1.32
  - 0.355
  size:
  - 0.71
  - 0.71
  - 0.71
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.54
  - 0.04
  - 0.46
  size:
  - 0.92
  - 0.92
  - 0.92
- id: o5
  label: box
  confidence: 1.0
  center:
  - 2.32
  - 2.93
  - 0.565
  size:
  - 1.13
  - 1.13
  - 1.13
- id: o6
  label: box
  confidence: 1.0
  center:
  - 0.5
  - -1.6
  - 0.42
  size:
  - 0.84
  - 0.84
  - 0.84
- id: o7
  label: box
  confidence: 1.0
  center:
  - 1.56
  - -4.69
  - 0.27
  size:
  - 0.54
  - 0.54
  - 0.54
- id: o8
  label: box
  confidence: 1.0
  center:
  - -2.12
  - -3.85
  - 0.465
  size:
  - 0.93
  - 0.93
  - 0.93
seed: 30000
