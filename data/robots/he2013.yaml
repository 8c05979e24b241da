# The reference robot: HE Liang et al., "Precision synergy control technology
# for multi-arm space robots" (2013), Tables 1-3, with the conventions fixed in
# the project's reference-robot digest (mount orientations, joint axes,
# inertia reference points, collision geometry).
#
# Units: SI (m, kg, kg m^2). Angles in radians unless a key ends in _deg.
# Frames: every vector of a body is in that body's own frame; a link's frame
# has its origin at its inboard joint (the hinge).
format: srw-robot/1
name: he2013

base:
  name: base
  mass: 3600.0
  com: [0.0, 0.0, 0.0]            # the base frame origin is its centre of mass
  inertia:
    about: com                    # Table 3: the base inertia is central
    diagonal: [4500.0, 5876.0, 5913.0]
  collision:
    - {shape: cylinder, radius: 0.70, length: 1.30, center: [0, 0, 0], axis: [1, 0, 0]}

# The three arms are identical (Tables 2 and 3): arm 1 spells out its links,
# limits and allowed pairs once, and arms 2 and 3 refer to them (YAML aliases).
# joint.offset is r_{j-1,j} in the parent's frame (link 1: in the mount frame).
# inertia.about: origin = about the hinge, in link axes (digest, Table 3).
# collision: a capsule from the hinge to the next joint (link 7: to the tool).
# allowed_collisions: wrist housings that overlap by design (digest): never checked.
# joint_limits: the paper limits every joint torque to 50 N m; position and
# rate limits are not given by the paper and are left open.
arms:
  - name: arm1
    mount: {position: [0.65, 0.0, 0.6928], rpy_deg: [0, 0, 0]}
    tool_point: [0.0, 0.0, -0.3]  # r_{7,8}, in link 7's frame
    joint_limits: &he2013_limits {torque: 50.0}
    allowed_collisions: &he2013_allowed [[link3, link5], [link4, link6], [link5, link7]]
    links: &he2013_links
      - name: link1
        joint: {offset: [0.0, 0.0, 0.0], axis: [0, 0, 1]}
        mass: 5.0
        static_moment: [0.0, 0.0, 0.25]
        inertia: {about: origin, diagonal: [0.01979, 0.01979, 0.01025]}
        collision: [{shape: capsule, radius: 0.08, from: [0, 0, 0], to: [0.12, 0.0, 0.1]}]
      - name: link2
        joint: {offset: [0.12, 0.0, 0.1], axis: [0, -1, 0]}
        mass: 25.0
        static_moment: [12.5, 0.0, 0.0]
        inertia: {about: origin, diagonal: [0.0513, 11.036, 11.036]}
        collision: [{shape: capsule, radius: 0.07, from: [0, 0, 0], to: [1.0, 0.0, 0.12]}]
      - name: link3
        joint: {offset: [1.0, 0.0, 0.12], axis: [0, -1, 0]}
        mass: 25.0
        static_moment: [14.375, 0.0, 0.0]
        inertia: {about: origin, diagonal: [0.0513, 11.036, 11.036]}
        collision: [{shape: capsule, radius: 0.07, from: [0, 0, 0], to: [1.15, 0.0, 0.12]}]
      - name: link4
        joint: {offset: [1.15, 0.0, 0.12], axis: [0, -1, 0]}
        mass: 3.5
        static_moment: [0.2625, 0.0, 0.0]
        inertia: {about: origin, diagonal: [0.0107, 0.0294, 0.0294]}
        collision: [{shape: capsule, radius: 0.06, from: [0, 0, 0], to: [0.15, 0.0, 0.0]}]
      - name: link5
        joint: {offset: [0.15, 0.0, 0.0], axis: [0, 0, 1]}
        mass: 3.5
        static_moment: [0.2625, 0.0, 0.0]
        inertia: {about: origin, diagonal: [0.0107, 0.0294, 0.0294]}
        collision: [{shape: capsule, radius: 0.06, from: [0, 0, 0], to: [0.1, 0.0, 0.0]}]
      - name: link6
        joint: {offset: [0.1, 0.0, 0.0], axis: [1, 0, 0]}
        mass: 2.0
        static_moment: [0.1, 0.0, 0.0]
        inertia: {about: origin, diagonal: [0.0041, 0.00794, 0.00794]}
        collision: [{shape: capsule, radius: 0.06, from: [0, 0, 0], to: [0.1, 0.0, 0.0]}]
      - name: link7
        joint: {offset: [0.1, 0.0, 0.0], axis: [0, 0, 1]}
        mass: 6.0
        static_moment: [0.0, 0.0, -0.9]
        inertia: {about: origin, diagonal: [0.1838, 0.1838, 0.0123]}
        collision: [{shape: capsule, radius: 0.05, from: [0, 0, 0], to: [0.0, 0.0, -0.3]}]
  - name: arm2
    mount: {position: [0.65, 0.6, -0.3464], rpy_deg: [-120, 0, 0]}
    tool_point: [0.0, 0.0, -0.3]
    joint_limits: *he2013_limits
    allowed_collisions: *he2013_allowed
    links: *he2013_links
  - name: arm3
    mount: {position: [0.65, -0.6, -0.3464], rpy_deg: [-240, 0, 0]}
    tool_point: [0.0, 0.0, -0.3]
    joint_limits: *he2013_limits
    allowed_collisions: *he2013_allowed
    links: *he2013_links
