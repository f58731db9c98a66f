name: random_30042
description: seeded random scenario, 5 obstacles
start:
- -2.0
- 7.13
- 0.5
goal:
- 2.16
- -3.4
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
  - -1.96
  - -4.09
  - 0.505
  size:
  - 1.01
  - 1.01
  - 1.01
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.31
  - -5.0
  - 0.315
  size:
  - 0.63
  - 0.63
  - 0.63
- id: o3
  label: box
  confidence: 1.0
  center:
  - 0.66
  - 0.21
  - 0.4
  size:
  - 0.8
  - 0.8
  - 0.8
- id: o4
  label: box
  confidence: 1.0
  center:
  - 0.82
  - -1.16
  - 0.54
  size:
  - 1.08
  - 1.08
  - 1.08
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.85
  - -0.0
  - 0.31
  size:
  - 0.62
  - 0.62
  - 0.62
seed: 30042
