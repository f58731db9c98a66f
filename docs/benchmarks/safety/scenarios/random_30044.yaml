name: random_30044
description: seeded random scenario, 7 obstacles
start:
- 1.14
- 6.52
- 0.5
goal:
- 1.16
- -5.91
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
  - 0.94
  - -0.57
  - 0.53
  size:
  - 1.06
  - 1.06
  - 1.06
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.33
  - -3.72
  - 0.33
  size:
  - 0.66
  - 0.66
  - 0.66
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.32
  - 5.28
  - 0.26
  size:
  - 0.52
  - 0.52
  - 0.52
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.09
  - 0.89
  - 0.335
  size:
  - 0.67
  - 0.67
  - 0.67
- id: o5
  label: box
  confidence: 1.0
  center:
  - 1.87
  - -2.45
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o6
  label: box
  confidence: 1.0
  center:
  - -0.17
  - -5.24
  - 0.295
  size:
  - 0.59
  - 0.59
  - 0.59
- id: o7
  label: box
  confidence: 1.0
  center:
  - 2.0
  - 2.67
  - 0.43
  size:
  - 0.86
  - 0.86
  - 0.86
seed: 30044
