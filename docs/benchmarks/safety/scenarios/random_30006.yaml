name: random_30006
description: seeded random scenario, 2 obstacles
start:
- 0.52
- 6.87
- 0.5
goal:
- 0.68
- -5.72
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
  - -0.58
  - -4.98
  - 0.44
  size:
  - 0.88
  - 0.88
  - 0.88
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.21
  - -2.92
  - 0.505
  size:
  - 1.01
  - 1.01
  - 1.01
seed: 30006
