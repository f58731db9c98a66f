name: random_30016
description: seeded random scenario, 8 obstacles
start:
- -2.47
- 7.41
- 0.5
goal:
- 2.62
- -4.04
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
  - -0.53
  - 2.85
  - 0.5
  size:
  - 1.0
  - 1.0
  - 1.0
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.54
  - -3.67
  - 0.445
  size:
  - 0.89
  - 0.89
  - 0.89
- id: o3
  label: box
  confidence: 1.0
  center:
  - 0.79
  - -3.32
  - 0.485
  size:
  - 0.97
  - 0.97
  - 0.97
- id: o4
  label: box
  confidence: 1.0
  center:
  - 2.35
  - -1.15
  - 0.55
  size:
  - 1.1
  - 1.1
  - 1.1
- id: o5
  label: box
  confidence: 1.0
  center:
  - -0.33
  - -1.01
  - 0.425
  size:
  - 0.85
  - 0.85
  - 0.85
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.38
  - 4.06
  - 0.555
  size:
  - 1.11
  - 1.11
  - 1.11
- id: o7
  label: box
  confidence: 1.0
  center:
  - -2.36
  - -0.66
  - 0.37
  size:
  - 0.74
  - 0.74
  - 0.74
- id: o8
  label: box
  confidence: 1.0
  center:
  - -1.9
  - 4.86
  - 0.495
  size:
  - 0.99
  - 0.99
  - 0.99
seed: 30016
