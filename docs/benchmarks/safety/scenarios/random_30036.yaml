name: random_30036
description: seeded random scenario, 7 obstacles
start:
- -1.22
- 6.65
- 0.5
goal:
- -0.73
- -5.68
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
  - 2.25
  - 5.5
  - 0.34
  size:
  - 0.68
  - 0.68
  - 0.68
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.72
  - -0.59
  - 0.555
  size:
  - 1.11
  - 1.11
  - 1.11
- id: o3
  label: box
  confidence: 1.0
  center:
  - -2.35
  - 2.28
  - 0.325
  size:
  - 0.65
  - 0.65
  - 0.65
- id: o4
  label: box
  confidence: 1.0
  center:
  - 2.33
  - 3.89
  - 0.56
  size:
  - 1.12
  - 1.12
  - 1.12
- id: o5
  label: box
  confidence: 1.0
  center:
  - 0.76
  - -2.86
  - 0.57
  size:
  - 1.14
  - 1.14
  - 1.14
- id: o6
  label: box
  confidence: 1.0
  center:
  - -2.38
  - 4.22
  - 0.385
  size:
  - 0.77
  - 0.77
  - 0.77
- id: o7
  label: box
  confidence: 1.0
  center:
  - -1.19
  - -4.15
  - 0.505
  size:
  - 1.01
  - 1.01
  - 1.01
seed: 30036
