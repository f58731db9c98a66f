name: random_30033
description: seeded random scenario, 7 obstacles
start:
- -1.94
- 2.5
- 0.5
goal:
- -1.6
- -7.22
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
  - -1.68
  - 5.38
  - 0.325
  size:
  - 0.65
  - 0.65
  - 0.65
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.43
  - -3.53
  - 0.365
  size:
  - 0.73
  - 0.73
  - 0.73
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.8
  - -4.23
  - 0.295
  size:
  - 0.59
  - 0.59
  - 0.59
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.86
  - -1.3
  - 0.38
  size:
  - 0.76
  - 0.76
  - 0.76
- id: o5
  label: box
  confidence: 1.0
  center:
  - 2.2
  - -0.77
  - 0.255
  size:
  - 0.51
  - 0.51
  - 0.51
- id: o6
  label: box
  confidence: 1.0
  center:
  - -2.07
  - -4.63
  - 0.395
  size:
  - 0.79
  - 0.79
  - 0.79
- id: o7
  label: box
  confidence: 1.0
  center:
  - 2.67
  - 5.74
  - 0.255
  size:
  - 0.51
  - 0.51
  - 0.51
seed: 30033
