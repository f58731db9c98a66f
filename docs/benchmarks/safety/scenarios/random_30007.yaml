name: random_30007
description: seeded random scenario, 8 obstacles
start:
- 1.18
- 7.16
- 0.5
goal:
- -1.62
- -2.2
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
  - -0.38
  - -5.31
  - 0.265
  size:
  - 0.53
  - 0.53
  - 0.53
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.65
  - -1.56
  - 0.575
  size:
  - 1.15
  - 1.15
  - 1.15
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.27
  - 1.35
  - 0.52
  size:
  - 1.04
  - 1.04
  - 1.04
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.59
  - -4.22
  - 0.26
  size:
  - 0.52
  - 0.52
  - 0.52
- id: o5
  label: box
  confidence: 1.0
  center:
  - -2.44
  - -3.56
  - 0.39
  size:
  - 0.78
  - 0.78
  - 0.78
- id: o6
  label: box
  confidence: 1.0
  center:
  - -2.17
  - 0.85
  - 0.505
  size:
  - 1.01
  - 1.01
  - 1.01
- id: o7
  label: box
  confidence: 1.0
  center:
  - -2.33
  - 4.05
  - 0.39
  size:
  - 0.78
  - 0.78
  - 0.78
- id: o8
  label: box
  confidence: 1.0
  center:
  - 1.64
  - -4.93
  - 0.335
  size:
  - 0.67
  - 0.67
  - 0.67
seed: 30007
