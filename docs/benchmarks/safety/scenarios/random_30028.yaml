name: random_30028
description: seeded random scenario, 2 obstacles
start:
- 0.01
- 2.4
- 0.5
goal:
- 2.35
- -6.18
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
  - 4.03
  - 0.565
  size:
  - 1.13
  - 1.13
  - 1.13
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.87
  - -5.25
  - 0.28
  size:
  - 0.56
  - 0.56
  - 0.56
seed: 30028
