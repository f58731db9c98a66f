name: random_30048
description: seeded random scenario, 5 obstacles
start:
- -2.04
- 3.84
- 0.5
goal:
- 2.1
- -5.28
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
  - -2.31
  - -1.9
  - 0.445
  size:
  - 0.89
  - 0.89
  - 0.89
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.29
  - -4.25
  - 0.465
  size:
  - 0.93
  - 0.93
  - 0.93
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.91
  - 1.56
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.07
  - 2.69
  - 0.455
  size:
  - 0.91
  - 0.91
  - 0.91
- id: o5
  label: box
  confidence: 1.0
  center:
  - -0.27
  - -0.95
  - 0.575
  size:
  - 1.15
  - 1.15
  - 1.15
seed: 30048
