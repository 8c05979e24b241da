# Defect: A list that is never closed (line 4).
format: srw-state/1
base:
  position: [0, 0, 0
  velocity: [0, 0, 0]
