name: random_30002
description: seeded random scenario, 7 obstacles
start:
- 1.39
- 6.4
- 0.5
goal:
- -0.86
- -2.03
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
  - -0.34
  - 1.16
  - 0.595
  size:
  - 1.19
  - 1.19
  - 1.19
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.18
  - -3.29
  - 0.525
  size:
  - 1.05
  - 1.05
  - 1.05
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.62
  - 3.7
  - 0.49
  size:
  - 0.98
  - 0.98
  - 0.98
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.95
  - -4.53
  - 0.48
  size:
  - 0.96
  - 0.96
  - 0.96
- id: o5
  label: box
  confidence: 1.0
  center:
  - 1.1
  - -1.63
  - 0.365
  size:
  - 0.73
  - 0.73
  - 0.73
- id: o6
  label: box
  confidence: 1.0
  center:
  - -1.89
  - -0.83
  - 0.43
  size:
  - 0.86
  - 0.86
  - 0.86
- id: o7
  label: box
  confidence: 1.0
  center:
  - 2.33
  - 2.85
  - 0.475
  size:
  - 0.95
  - 0.95
  - 0.95
seed: 30002
