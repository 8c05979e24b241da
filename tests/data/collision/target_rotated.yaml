# A valid target, rotated 30 deg about z and 90 deg about x (quaternion), off centre.
format: srw-target/1
name: crate
pose:
  position: [3.0, 0.5, -0.2]
  attitude_quaternion: [0.6830127, 0.6830127, 0.1830127, 0.1830127]
box:
  size: [0.8, 0.6, 0.4]
  center: [0.1, 0.0, 0.0]
mass: 800            # the capture extension's keys are accepted (planning/ reads them)
handles: []
