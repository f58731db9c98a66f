name: random_30003
description: seeded random scenario, 2 obstacles
start:
- -0.31
- 5.89
- 0.5
goal:
- -1.8
- -5.33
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
  - -2.27
  - -2.46
  - 0.505
  size:
  - 1.01
  - 1.01
  - 1.01
- id: o2
  label: box
  confidence: 1.0
  center:
  - 0.05
  - 0.84
  - 0.56
  size:
  - 1.12
  - 1.12
  - 1.12
seed: 30003
