name: random_30009
description: seeded random scenario, 5 obstacles
start:
- 2.11
- 6.59
- 0.5
goal:
- -0.03
- -4.23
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
  - -2.61
  - -4.94
  - 0.39
  size:
  - 0.78
  - 0.78
  - 0.78
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.07
  - 1.89
  - 0.485
  size:
  - 0.97
  - 0.97
  - 0.97
- id: o3
  label: box
  confidence: 1.0
  center:
  - 2.21
  - 2.57
  - 0.35
  size:
  - 0.7
  - 0.7
  - 0.7
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.91
  - 4.62
  - 0.465
  size:
  - 0.93
  - 0.93
  - 0.93
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.19
  - -5.34
  - 0.305
  size:
  - 0.61
  - 0.61
  - 0.61
seed: 30009
