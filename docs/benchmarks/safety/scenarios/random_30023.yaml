name: random_30023
description: seeded random scenario, 5 obstacles
start:
- 1.15
- 7.28
- 0.5
goal:
- 1.95
- -7.33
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
  - 1.25
  - -2.12
  - 0.39
  size:
  - 0.78
  - 0.78
  - 0.78
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.18
  - 2.07
  - 0.58
  size:
  - 1.16
  - 1.16
  - 1.16
- id: o3
  label: box
  confidence: 1.0
  center:
  - 0.94
  - 1.62
  - 0.545
  size:
  - 1.09
  - 1.09
  - 1.09
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.3
  - -2.65
  - 0.485
  size:
  - 0.97
  - 0.97
  - 0.97
- id: o5
  label: box
  confidence: 1.0
  center:
  - 1.85
  - -4.1
  - 0.355
  size:
  - 0.71
  - 0.71
  - 0.71
seed: 30023
