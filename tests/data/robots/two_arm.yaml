# A test robot unlike the reference: two dissimilar arms (7 and 3 joints) on
# one base, mounted on different faces with general orientations (one by
# roll-pitch-yaw, one by quaternion), oblique joint axes and link inertias
# with products of inertia. It proves the model handles n arms x m_i joints
# (here 2 arms, 7 + 3 joints) and general mass data; the numbers are made up
# but physical (positive-definite central inertias that satisfy the triangle
# inequality).
#
# Units: SI (m, kg, kg m^2). Angles in radians unless a key ends in _deg.
# Frames: every vector of a body is in that body's own frame; a link's frame
# has its origin at its inboard joint (the hinge).
format: srw-robot/1
name: two_arm

base:
  name: bus
  mass: 1500.0
  static_moment: [0.0, 0.0, 0.0]
  inertia:
    about: com
    diagonal: [900.0, 1100.0, 1250.0]
  collision:
    - {shape: cylinder, radius: 0.6, length: 1.2, center: [0, 0, 0], axis: [0, 0, 1]}

arms:
  - name: long
    mount: {position: [0.6, 0.3, 0.4], quaternion: [0.9, 0.1, -0.3, 0.2]}  # normalised by the loader
    tool_point: [0.0, 0.05, -0.25]
    joint_limits: {torque: 60.0, position_deg: [-170, 170]}
    links:
      - name: link1
        joint: {offset: [0.0, 0.0, 0.08], axis: [0, 0, 1]}
        mass: 6.0
        com: [0.01, 0.0, 0.05]
        inertia:
          about: com
          matrix: [[0.0206359, -0.00095427, 0.00270694], [-0.00095427, 0.0325771, -0.00234554], [0.00270694, -0.00234554, 0.031787]]
      - name: link2
        joint: {offset: [0.1, 0.0, 0.1], axis: [0, 1, 0]}
        mass: 18.0
        static_moment: [7.2, 0.0, 0.9]
        inertia:
          about: origin
          matrix: [[0.541673, 0.0456044, -0.38146], [0.0456044, 3.01033, 0.159303], [-0.38146, 0.159303, 3.32799]]
      - name: link3
        joint: {offset: [0.85, 0.0, 0.1], axis: [0, -1, 0.1]}
        mass: 16.0
        com: [0.02, 0.01, -0.4]
        inertia:
          about: com
          matrix: [[0.588286, 0.00694583, 0.100072], [0.00694583, 0.603832, -0.0110893], [0.100072, -0.0110893, 0.037882]]
      - name: link4
        joint: {offset: [0.0, 0.0, -0.8], axis: [1, 0, 0]}
        mass: 3.0
        com: [0.06, 0.01, 0.0]
        inertia:
          about: origin
          matrix: [[0.0102459, -0.00208827, 0.000553294], [-0.00208827, 0.0195912, 0.00144264], [0.000553294, 0.00144264, 0.0223629]]
      - name: link5
        joint: {offset: [0.12, 0.0, 0.0], axis: [0, 0, 1]}
        mass: 2.5
        com: [0.05, 0.0, 0.02]
        inertia:
          about: com
          matrix: [[0.00976614, 0.00129454, 0.000709089], [0.00129454, 0.00963379, -0.00058918], [0.000709089, -0.00058918, 0.00760008]]
      - name: link6
        joint: {offset: [0.1, 0.0, 0.02], axis: [0.2, 1, 0]}
        mass: 1.5
        static_moment: [0.045, 0.0, 0.015]
        inertia:
          about: origin
          matrix: [[0.00433309, -0.0003618, -0.000944127], [-0.0003618, 0.00594874, 0.000351858], [-0.000944127, 0.000351858, 0.00521817]]
      - name: link7
        joint: {offset: [0.08, 0.0, 0.0], axis: [1, 0, 0], limits: {position_deg: [-90, 90], torque: 20.0}}
        mass: 5.0
        com: [0.0, 0.02, -0.12]
        inertia:
          about: com
          matrix: [[0.0407283, -0.000855424, 0.0162981], [-0.000855424, 0.0499211, 0.0015037], [0.0162981, 0.0015037, 0.0213506]]
  - name: short
    mount: {position: [-0.5, -0.2, -0.45], rpy_deg: [180, 30, -70]}
    tool_point: [1.1, 0.0, 0.0]
    links:
      - name: link1
        joint: {offset: [0.0, 0.0, 0.0], axis: [0, 0, 1]}
        mass: 10.0
        com: [0.0, 0.02, 0.1]
        inertia:
          about: com
          matrix: [[0.0898973, -0.016239, 0.00107356], [-0.016239, 0.107932, -0.00709172], [0.00107356, -0.00709172, 0.10217]]
      - name: link2
        joint: {offset: [0.05, 0.0, 0.2], axis: [0.1, -1, 0.05]}
        mass: 30.0
        com: [0.6, 0.02, 0.0]
        inertia:
          about: origin
          matrix: [[0.554675, -0.219265, -0.673271], [-0.219265, 12.2993, 0.0934544], [-0.673271, 0.0934544, 11.84]]
      - name: link3
        joint: {offset: [1.2, 0.0, 0.0], axis: [0, 0, 1]}
        mass: 7.0
        com: [0.5, -0.01, 0.0]
        inertia:
          about: com
          matrix: [[0.13402, 0.0702636, 0.0474639], [0.0702636, 0.126114, -0.0469177], [0.0474639, -0.0469177, 0.179866]]
