# Defect: link 'forearm' (arms[0].links[2]) has no collision geometry.
# Otherwise tests/data/robots/one_arm.yaml: one arm of four joints on a small
# servicer, mounted with a skewed orientation, with oblique joint axes and
# link inertias whose principal axes are not the link axes. It proves the
# model handles n arms x m_i joints (here 1 x 4) and general mass data; the
# numbers are made up but physical (positive-definite central inertias that
# satisfy the triangle inequality).
#
# Units: SI (m, kg, kg m^2). Angles in radians unless a key ends in _deg.
# Frames: every vector of a body is in that body's own frame; a link's frame
# has its origin at its inboard joint (the hinge).
format: srw-robot/1
name: one_arm

base:
  name: servicer
  mass: 850.0
  com: [0.0, 0.0, 0.0]
  inertia:
    about: com
    diagonal: [310.0, 420.0, 390.0]
  collision:
    - {shape: box, size: [1.0, 1.2, 1.1], center: [0, 0, 0]}

arms:
  - name: manipulator
    mount: {position: [0.45, -0.2, 0.55], rpy_deg: [25, -35, 50]}
    tool_point: [0.15, 0.02, -0.05]
    joint_limits: {torque: 40.0, rate_deg: 30.0}
    allowed_collisions: [[shoulder, forearm]]
    links:
      - name: shoulder
        joint: {offset: [0.0, 0.0, 0.05], axis: [0, 0, 1]}
        mass: 8.0
        com: [0.0, 0.01, 0.06]
        inertia:
          about: com
          matrix: [[0.0507881, -0.00158196, 0.00329341], [-0.00158196, 0.0651653, -0.00476385], [0.00329341, -0.00476385, 0.0640465]]
        collision: [{shape: capsule, radius: 0.07, from: [0, 0, 0], to: [0.1, 0.05, 0.15]}]
      - name: upper_arm
        joint: {offset: [0.1, 0.05, 0.15], axis: [0.3, -1.0, 0.2]}   # normalised by the loader
        mass: 15.0
        com: [0.45, 0.02, 0.03]
        inertia:
          about: origin
          matrix: [[0.767879, -0.0269323, 0.128718], [-0.0269323, 3.88799, -0.207978], [0.128718, -0.207978, 3.31813]]
        collision: [{shape: capsule, radius: 0.06, from: [0, 0, 0], to: [0.9, 0.05, 0.1]}]
      - name: forearm
        joint: {offset: [0.9, 0.05, 0.1], axis: [0, -1, 0]}
        mass: 12.0
        com: [0.4, 0.0, -0.02]
        inertia:
          about: com
          matrix: [[0.452416, 0.32772, -0.0505744], [0.32772, 0.317892, 0.0658538], [-0.0505744, 0.0658538, 0.689692]]
      - name: wrist
        joint: {offset: [0.8, -0.04, 0.05], axis: [1.0, 0.4, 0.0]}
        mass: 4.0
        static_moment: [0.2, -0.04, 0.08]
        inertia:
          about: origin
          matrix: [[0.0218648, 0.00127933, -0.00261677], [0.00127933, 0.0285779, 0.00440659], [-0.00261677, 0.00440659, 0.0335573]]
        collision: [{shape: capsule, radius: 0.04, from: [0, 0, 0], to: [0.15, 0.02, -0.05]}]
