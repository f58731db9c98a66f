name: random_30030
description: seeded random scenario, 3 obstacles
start:
- 2.16
- 4.46
- 0.5
goal:
- 2.6
- -6.33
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
  - -0.19
  - 3.5
  - 0.32
  size:
  - 0.64
  - 0.64
  - 0.64
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.73
  - -2.4
  - 0.475
  size:
  - 0.95
  - 0.95
  - 0.95
- id: o3
  label: box
  confidence: 1.0
  center:
  - 2.55
  - 0.65
  - 0.275
  size:
  - 0.55
  - 0.55
  - 0.55
seed: 30030
