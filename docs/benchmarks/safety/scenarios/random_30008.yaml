name: random_30008
description: seeded random scenario, 5 obstacles
start:
- -2.12
- 3.86
- 0.5
goal:
- -1.53
- -5.14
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
  - -0.13
  - -1.64
  - 0.455
  size:
  - 0.91
  - 0.91
  - 0.91
- id: o2
  label: box
  confidence: 1.0
  center:
  - -1.67
  - 0.69
  - 0.29
  size:
  - 0.58
  - 0.58
  - 0.58
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.01
  - 3.29
  - 0.54
  size:
  - 1.08
  - 1.08
  - 1.08
- id: o4
  label: box
  confidence: 1.0
  center:
  - -1.39
  - 1.5
  - 0.295
  size:
  - 0.59
  - 0.59
  - 0.59
- id: o5
  label: box
  confidence: 1.0
  center:
  - 2.18
  - 1.85
  - 0.53
  size:
  - 1.06
  - 1.06
  - 1.06
seed: 30008
