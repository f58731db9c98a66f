name: random_30041
description: seeded random scenario, 5 obstacles
start:
- 1.37
- 7.48
- 0.5
goal:
- -0.75
- -4.19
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
  - -2.66
  - -3.9
  - 0.28
  size:
  - 0.56
  - 0.56
  - 0.56
- id: o2
  label: box
  confidence: 1.0
  center:
  - -2.61
  - -5.59
  - 0.28
  size:
  - 0.56
  - 0.56
  - 0.56
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.03
  - -2.36
  - 0.31
  size:
  - 0.62
  - 0.62
  - 0.62
- id: o4
  label: box
  confidence: 1.0
  center:
  - -2.01
  - 3.13
  - 0.285
  size:
  - 0.57
  - 0.57
  - 0.57
- id: o5
  label: box
  confidence: 1.0
  center:
  - 1.29
  - 0.81
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
seed: 30041
