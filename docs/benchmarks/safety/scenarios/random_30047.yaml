name: random_30047
description: seeded random scenario, 2 obstacles
start:
- 1.61
- 2.97
- 0.5
goal:
- 1.79
- -7.21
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
  - 1.9
  - -1.42
  - 0.29
  size:
  - 0.58
  - 0.58
  - 0.58
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.58
  - -5.45
  - 0.3
  size:
  - 0.6
  - 0.6
  - 0.6
seed: 30047
