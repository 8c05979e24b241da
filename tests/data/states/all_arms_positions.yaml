# Every arm at the paper's stowed posture, given once for all arms;
# per_arm_positions.yaml lists it for each arm.
format: srw-state/1
joints:
  unit: deg
  all_arms_positions: [-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0]
  all_arms_rates: [1, 2, 3, 4, 5, 6, 7]
