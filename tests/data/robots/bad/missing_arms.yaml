# Defect: The robot has no 'arms'.
#
format: srw-robot/1
name: tiny
base:
  mass: 100.0
  com: [0, 0, 0]
  inertia: {about: com, diagonal: [10.0, 12.0, 14.0]}
  collision:
    - {shape: sphere, radius: 0.5}
