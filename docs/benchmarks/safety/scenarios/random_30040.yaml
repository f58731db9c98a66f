name: random_30040
description: seeded random scenario, 7 obstacles
start:
- -0.65
- 7.06
- 0.5
goal:
- -0.11
- -6.78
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
  - -2.1
  - 2.77
  - 0.57
  size:
  - 1.14
  - 1.14
  - 1.14
- id: o2
  label: box
  confidence: 1.0
  center:
  - 2.11
  - -2.28
  - 0.55
  size:
  - 1.1
  - 1.1
  - 1.1
- id: o3
  label: box
  confidence: 1.0
  center:
  - -1.75
  - -4.47
  - 0.545
  size:
  - 1.09
  - 1.09
  - 1.09
- id: o4
  label: box
  confidence: 1.0
  center:
  - 1.35
  - 3.39
  - 0.425
  size:
  - 0.85
  - 0.85
  - 0.85
- id: o5
  label: box
  confidence: 1.0
  center:
  - -0.17
  - -2.41
  - 0.45
  size:
  - 0.9
  - 0.9
  - 0.9
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.21
  - 4.49
  - 0.385
  size:
  - 0.77
  - 0.77
  - 0.77
- id: o7
  label: box
  confidence: 1.0
  center:
  - -2.12
  - 0.35
  - 0.29
  size:
  - 0.58
  - 0.58
  - 0.58
seed: 30040
