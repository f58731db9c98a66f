name: random_30026
description: seeded random scenario, 8 obstacles
start:
- -1.72
- 6.69
- 0.5
goal:
- 1.67
- -5.97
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
  - -2.08
  - 1.1
  - 0.4
  size:
  - 0.8
  - 0.8
  - 0.8
- id: o2
  label: box
  confidence: 1.0
  center:
  - 1.33
  - 2.21
  - 0.565
  size:
  - 1.13
  - 1.13
  - 1.13
- id: o3
  label: box
  confidence: 1.0
  center:
  - -0.11
  - -5.32
  - 0.425
  size:
  - 0.85
  - 0.85
  - 0.85
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.97
  - 4.67
  - 0.505
  size:
  - 1.01
  - 1.01
  - 1.01
- id: o5
  label: box
  confidence: 1.0
  center:
  - -1.52
  - 2.6
  - 0.275
  size:
  - 0.55
  - 0.55
  - 0.55
- id: o6
  label: box
  confidence: 1.0
  center:
  - 0.78
  - -4.26
  - 0.335
  size:
  - 0.67
  - 0.67
  - 0.67
- id: o7
  label: box
  confidence: 1.0
  center:
  - -1.4
  - -4.46
  - 0.395
  size:
  - 0.79
  - 0.79
  - 0.79
- id: o8
  label: box
  confidence: 1.0
  center:
  - -2.4
  - 4.38
  - 0.585
  size:
  - 1.17
  - 1.17
  - 1.17
seed: 30026
