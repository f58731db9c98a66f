name: random_30014
description: seeded random scenario, 7 obstacles
start:
- 0.17
- 5.18
- 0.5
goal:
- 1.37
- -3.52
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
  - -1.62
  - -1.78
  - 0.495
  size:
  - 0.99
  - 0.99
  - 0.99
- id: o2
  label: box
  confidence: 1.0
  center:
  - -0.52
  - -2.98
  - 0.44
  size:
  - 0.88
  - 0.88
  - 0.88
- id: o3
  label: box
  confidence: 1.0
  center:
  - 1.34
  - 1.04
  - 0.45
  size:
  - 0.9
  - 0.9
  - 0.9
- id: o4
  label: box
  confidence: 1.0
  center:
  - -0.4
  - -5.1
  - 0.47
  size:
  - 0.94
  - 0.94
  - 0.94
- id: o5
  label: box
  confidence: 1.0
  center:
  - 2.27
  - -5.31
  - 0.54
  size:
  - 1.08
  - 1.08
  - 1.08
- id: o6
  label: box
  confidence: 1.0
  center:
  - 1.43
  - 4.34
  - 0.325
  size:
  - 0.65
  - 0.65
  - 0.65
- id: o7
  label: box
  confidence: 1.0
  center:
  - 2.47
  - 2.18
  - 0.355
  size:
  - 0.71
  - 0.71
  - 0.71
seed: 30014
