name: random_30035
description: seeded random scenario, 8 obstacles
start:
- 1.7
- 5.41
- 0.5
goal:
- 0.8
- -7.47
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
  - -1.43
  - -4.18
  - 0.53
  size:
  - 1.06
  - 1.06
  - 1.06
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.15
  - 0.71
  - 0.345
  size:
  - 0.69
  - 0.69
  - 0.69
- id: o3
  label: box
  confidence: 1.0
  center:
  - 0.57
  - -0.86
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.27
  - 5.3
  - 0.47
  size:
  - 0.94
  - 0.94
  - 0.94
- id: o5
  label: box
  confidence: 1.0
  center:
  - -2.52
  - -3.46
  - 0.305
  size:
  - 0.61
  - 0.61
  - 0.61
- id: o6
  label: box
  confidence: 1.0
  center:
  - -2.13
  - 3.81
  - 0.33
  size:
  - 0.66
  - 0.66
  - 0.66
- id: o7
  label: box
  confidence: 1.0
  center:
  - -1.92
  - -0.05
  - 0.265
  size:
  - 0.53
  - 0.53
  - 0.53
- id: o8
  label: box
  confidence: 1.0
  center:
  - -1.23
  - 2.54
  - 0.55
  size:
  - 1.1
  - 1.1
  - 1.1
seed: 30035
