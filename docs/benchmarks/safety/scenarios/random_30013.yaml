name: random_30013
description: seeded random scenario, 8 obstacles
start:
- 2.35
- 4.19
- 0.5
goal:
- -1.42
- -6.88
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
  - -1.94
  - -4.18
  - 0.47
  size:
  - 0.94
  - 0.94
  - 0.94
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.78
  - 1.83
  - 0.33
  size:
  - 0.66
  - 0.66
  - 0.66
- id: o3
  label: box
  confidence: 1.0
  center:
  - 2.24
  - 5.58
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.17
  - -4.29
  - 0.555
  size:
  - 1.11
  - 1.11
  - 1.11
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.3
  - -5.55
  - 0.445
  size:
  - 0.89
  - 0.89
  - 0.89
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.09
  - 4.52
  - 0.28
  size:
  - 0.56
  - 0.56
  - 0.56
- id: o7
  label: box
  confidence: 1.0
  center:
  - -0.84
  - -0.05
  - 0.44
  size:
  - 0.88
  - 0.88
  - 0.88
- id: o8
  label: box
  confidence: 1.0
  center:
  - 1.73
  - 1.23
  - 0.29
  size:
  - 0.58
  - 0.58
  - 0.58
seed: 30013
