# A servicer carrying the hand-written third-party arm (third_party_arm.urdf)
# through `arms[i].urdf`: the arm's base_link is placed at the mount, the tool
# point is tool0's origin (tool_point is in the tip_link frame).
format: srw-robot/1
name: third_party_mounted
base:
  mass: 800.0
  com: [0, 0, 0]
  inertia: {about: com, matrix: [[320, 4, -2], [4, 290, 3], [-2, 3, 350]]}
  collision:
    - {shape: box, size: [1.2, 1.0, 1.0]}
arms:
  - name: acme
    mount: {position: [0.6, 0.1, 0.5], rpy_deg: [20, -35, 40]}
    urdf: {file: third_party_arm.urdf, base_link: base_link, tip_link: tool0}
    allowed_collisions: [[shoulder_link, forearm_link]]
