name: random_30011
description: seeded random scenario, 2 obstacles
start:
- 1.49
- 3.87
- 0.5
goal:
- -1.9
- -6.86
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
  - -0.97
  - -0.56
  - 0.41
  size:
  - 0.82
  - 0.82
  - 0.82
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.44
  - -1.07
  - 0.33
  size:
  - 0.66
  - 0.66
  - 0.66
seed: 30011
