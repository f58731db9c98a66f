name: random_30024
description: seeded random scenario, 2 obstacles
start:
- 1.56
- 7.5
- 0.5
goal:
- 1.47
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
  - 1.81
  - 4.34
  - 0.49
  size:
  - 0.98
  - 0.98
  - 0.98
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.18
  - 4.18
  - 0.435
  size:
  - 0.87
  - 0.87
  - 0.87
seed: 30024
