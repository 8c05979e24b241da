# Defect: Link l3 (arms[0].links[2]) has mass .nan.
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
    allowed_collisions: [[l1, l3]]
    links:
      - name: l1
        joint: {offset: [0, 0, 0], axis: [0, 0, 1]}
        mass: 2.0
        com: [0.15, 0, 0]
        inertia: {diagonal: [0.01, 0.06, 0.06]}
        collision: [{shape: capsule, radius: 0.05, from: [0, 0, 0], to: [0.3, 0, 0]}]
      - name: l2
        joint: {offset: [0.3, 0, 0], axis: [0, 1, 0]}
        mass: 2.0
        static_moment: [0.3, 0, 0]
        inertia: {about: origin, diagonal: [0.01, 0.06, 0.06]}
      - name: l3
        joint: {offset: [0.3, 0, 0], axis: [0, 1, 0]}
        mass: .nan
        com: [0.1, 0, 0]
        inertia: {diagonal: [0.005, 0.03, 0.03]}
