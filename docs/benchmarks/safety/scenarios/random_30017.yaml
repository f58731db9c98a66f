name: random_30017
description: seeded random scenario, 4 obstacles
start:
- -1.77
- 3.62
- 0.5
goal:
- 2.34
- -4.16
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
  - 0.39
  - 4.6
  - 0.44
  size:
  - 0.88
  - 0.88
  - 0.88
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.45
  - 1.6
  - 0.495
  size:
  - 0.99
  - 0.99
  - 0.99
- id: o3
  label: box
  confidence: 1.0
  center:
  - 2.06
  - 4.22
  - 0.56
  size:
  - 1.12
  - 1.12
  - 1.12
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.19
  - -0.6
  - 0.505
  size:
  - 1.01
  - 1.01
  - 1.01
seed: 30017
