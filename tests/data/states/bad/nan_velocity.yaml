# Defect: The base velocity's y component is .nan.
format: srw-state/1
base:
  velocity: [0, .nan, 0]
