name: random_30001
description: seeded random scenario, 7 obstacles
start:
- 1.26
- 4.24
- 0.5
goal:
- -2.67
- -5.3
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
  - 0.03
  - 1.46
  - 0.55
  size:
  - 1.1
  - 1.1
  - 1.1
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.12
  - -3.93
  - 0.56
  size:
  - 1.12
  - 1.12
  - 1.12
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.23
  - -5.44
  - 0.37
  size:
  - 0.74
  - 0.74
  - 0.74
- id: o4
  label: box
  confidence: 1.0
  center:
  - 2.47
  - 2.03
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o5
  label: box
  confidence: 1.0
  center:
  - -2.29
  - 3.81
  - 0.56
  size:
  - 1.12
  - 1.12
  - 1.12
- id: o6
  label: box
  confidence: 1.0
  center:
  - -2.12
  - 0.12
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o7
  label: box
  confidence: 1.0
  center:
  - 2.14
  - -2.53
  - 0.48
  size:
  - 0.96
  - 0.96
  - 0.96
seed: 30001
