# Defect: The arm's 'links' is an empty list.
#
format: srw-robot/1
name: tiny
base:
  mass: 100.0
  com: [0, 0, 0]
  inertia: {about: com, diagonal: [10.0, 12.0, 14.0]}
  collision:
    - {shape: sphere, radius: 0.5}
arms:
  - name: arm
    mount: {position: [0.5, 0, 0]}
    tool_point: [0.3, 0, 0]
    allowed_collisions: []
    links: []
