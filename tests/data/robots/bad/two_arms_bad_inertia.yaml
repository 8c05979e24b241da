# Defect: the second arm's fourth link (arms[1].links[3], indices from 0) has
# an inertia, about its centre of mass, with principal moments -0.02, 0.01, 0.03.
format: srw-robot/1
name: two_arms
base:
  mass: 100.0
  com: [0, 0, 0]
  inertia: {about: com, diagonal: [10.0, 12.0, 14.0]}
arms:
  - name: a
    mount: {position: [0.5, 0, 0]}
    tool_point: [0.3, 0, 0]
    links:
      - name: l1
        joint: {offset: [0, 0, 0], axis: [0, 0, 1]}
        mass: 2.0
        com: [0.15, 0, 0]
        inertia: {about: com, diagonal: [0.01, 0.015, 0.015]}
  - name: b
    mount: {position: [-0.5, 0, 0], rpy_deg: [0, 0, 180]}
    tool_point: [0.3, 0, 0]
    links:
      - name: l1
        joint: {offset: [0, 0, 0], axis: [0, 0, 1]}
        mass: 2.0
        com: [0.15, 0, 0]
        inertia: {about: com, diagonal: [0.01, 0.015, 0.015]}
      - name: l2
        joint: {offset: [0.3, 0, 0], axis: [0, 1, 0]}
        mass: 2.0
        com: [0.15, 0, 0]
        inertia: {about: com, diagonal: [0.01, 0.015, 0.015]}
      - name: l3
        joint: {offset: [0.3, 0, 0], axis: [0, 1, 0]}
        mass: 2.0
        com: [0.15, 0, 0]
        inertia: {about: com, diagonal: [0.01, 0.015, 0.015]}
      - name: l4
        joint: {offset: [0.3, 0, 0], axis: [1, 0, 0]}
        mass: 2.0
        com: [0.15, 0, 0]
        inertia: {about: com, matrix: [[0.01, 0, 0], [0, 0.005, 0.025], [0, 0.025, 0.005]]}
