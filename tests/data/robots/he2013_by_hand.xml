<!--
  The reference robot (HE Liang et al. 2013) written by hand from the tables
  of the project's digest (shared spec reference-robot.md), for MuJoCo, with
  no help from the robot file, its loader or the MJCF exporter. It is the
  independent description that tests/core/test_mujoco_hand_written_robot.cpp
  compares core against.

  Read from the digest, not from data/robots/he2013.yaml:
  - Base: 3600 kg, inertia diag(4500, 5876, 5913) about its centre of mass,
    which is the base frame's origin; a free joint (MuJoCo: linear velocity in
    the world frame, angular in the body frame, as core's u).
  - Mounts (Table 1) and their convention: arm i's mount frame is the base
    frame turned about base x by -120 deg (i - 1).
  - Joint j sits at r_{j-1,j} (Table 2) in link j-1's frame; axes
    a = [+z, -y, -y, -y, +z, +x, +z]; at zero angle every link frame is
    parallel to its mount frame.
  - Table 3: static moment S = m c in the link frame; link inertias are about
    the hinge (the frame origin). MuJoCo wants the central inertia at c:
    J_central = J_hinge - m (|c|^2 1 - c c^T). Every c lies on one axis, so
    J_central stays diagonal: the entries below are that subtraction, done
    by hand and shown beside each body.
  - The tool point r_{7,8} = [0 0 -0.3] in link 7's frame.
  No geometry (no contacts), no gravity, no actuators, no damping or armature.
-->
<mujoco model="he2013_by_hand">
  <compiler angle="degree" inertiafromgeom="false"/>
  <option gravity="0 0 0" timestep="0.001" integrator="RK4"/>
  <worldbody>
    <body name="base" pos="0 0 0">
      <freejoint name="base_free"/>
      <inertial pos="0 0 0" mass="3600" diaginertia="4500 5876 5913"/>
      <!-- Arm 1: joint 1 at p_1 (Table 1), mount frame = base frame rotated about base x by 0 deg. -->
      <body name="a1_link1" pos="0.65 0 0.6928">
        <joint name="a1_j1" type="hinge" axis="0 0 1"/>
        <!-- c = S/m = [0 0 0.25]/5 = [0 0 0.05]; central = diag(0.01979, 0.01979, 0.01025) - 5 * 0.05^2 on x, y -->
        <inertial pos="0 0 0.05" mass="5" diaginertia="0.00729 0.00729 0.01025"/>
        <body name="a1_link2" pos="0.12 0 0.1">
          <joint name="a1_j2" type="hinge" axis="0 -1 0"/>
          <!-- c = [12.5 0 0]/25 = [0.5 0 0]; central = diag(0.0513, 11.036, 11.036) - 25 * 0.5^2 on y, z -->
          <inertial pos="0.5 0 0" mass="25" diaginertia="0.0513 4.786 4.786"/>
          <body name="a1_link3" pos="1 0 0.12">
            <joint name="a1_j3" type="hinge" axis="0 -1 0"/>
            <!-- c = [14.375 0 0]/25 = [0.575 0 0]; central y, z = 11.036 - 25 * 0.575^2 = 11.036 - 8.265625 -->
            <inertial pos="0.575 0 0" mass="25" diaginertia="0.0513 2.770375 2.770375"/>
            <body name="a1_link4" pos="1.15 0 0.12">
              <joint name="a1_j4" type="hinge" axis="0 -1 0"/>
              <!-- c = [0.2625 0 0]/3.5 = [0.075 0 0]; central y, z = 0.0294 - 3.5 * 0.075^2 = 0.0294 - 0.0196875 -->
              <inertial pos="0.075 0 0" mass="3.5" diaginertia="0.0107 0.0097125 0.0097125"/>
              <body name="a1_link5" pos="0.15 0 0">
                <joint name="a1_j5" type="hinge" axis="0 0 1"/>
                <!-- as link 4 -->
                <inertial pos="0.075 0 0" mass="3.5" diaginertia="0.0107 0.0097125 0.0097125"/>
                <body name="a1_link6" pos="0.1 0 0">
                  <joint name="a1_j6" type="hinge" axis="1 0 0"/>
                  <!-- c = [0.1 0 0]/2 = [0.05 0 0]; central y, z = 0.00794 - 2 * 0.05^2 = 0.00794 - 0.005 -->
                  <inertial pos="0.05 0 0" mass="2" diaginertia="0.0041 0.00294 0.00294"/>
                  <body name="a1_link7" pos="0.1 0 0">
                    <joint name="a1_j7" type="hinge" axis="0 0 1"/>
                    <!-- c = [0 0 -0.9]/6 = [0 0 -0.15]; central x, y = 0.1838 - 6 * 0.15^2 = 0.1838 - 0.135 -->
                    <inertial pos="0 0 -0.15" mass="6" diaginertia="0.0488 0.0488 0.0123"/>
                    <!-- r_{7,8}: the tool point; its frame is link 7's, translated -->
                    <site name="a1_tool" pos="0 0 -0.3"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <!-- Arm 2: joint 1 at p_2 (Table 1), mount frame = base frame rotated about base x by -120 deg. -->
      <body name="a2_link1" pos="0.65 0.6 -0.3464" axisangle="1 0 0 -120">
        <joint name="a2_j1" type="hinge" axis="0 0 1"/>
        <!-- c = S/m = [0 0 0.25]/5 = [0 0 0.05]; central = diag(0.01979, 0.01979, 0.01025) - 5 * 0.05^2 on x, y -->
        <inertial pos="0 0 0.05" mass="5" diaginertia="0.00729 0.00729 0.01025"/>
        <body name="a2_link2" pos="0.12 0 0.1">
          <joint name="a2_j2" type="hinge" axis="0 -1 0"/>
          <!-- c = [12.5 0 0]/25 = [0.5 0 0]; central = diag(0.0513, 11.036, 11.036) - 25 * 0.5^2 on y, z -->
          <inertial pos="0.5 0 0" mass="25" diaginertia="0.0513 4.786 4.786"/>
          <body name="a2_link3" pos="1 0 0.12">
            <joint name="a2_j3" type="hinge" axis="0 -1 0"/>
            <!-- c = [14.375 0 0]/25 = [0.575 0 0]; central y, z = 11.036 - 25 * 0.575^2 = 11.036 - 8.265625 -->
            <inertial pos="0.575 0 0" mass="25" diaginertia="0.0513 2.770375 2.770375"/>
            <body name="a2_link4" pos="1.15 0 0.12">
              <joint name="a2_j4" type="hinge" axis="0 -1 0"/>
              <!-- c = [0.2625 0 0]/3.5 = [0.075 0 0]; central y, z = 0.0294 - 3.5 * 0.075^2 = 0.0294 - 0.0196875 -->
              <inertial pos="0.075 0 0" mass="3.5" diaginertia="0.0107 0.0097125 0.0097125"/>
              <body name="a2_link5" pos="0.15 0 0">
                <joint name="a2_j5" type="hinge" axis="0 0 1"/>
                <!-- as link 4 -->
                <inertial pos="0.075 0 0" mass="3.5" diaginertia="0.0107 0.0097125 0.0097125"/>
                <body name="a2_link6" pos="0.1 0 0">
                  <joint name="a2_j6" type="hinge" axis="1 0 0"/>
                  <!-- c = [0.1 0 0]/2 = [0.05 0 0]; central y, z = 0.00794 - 2 * 0.05^2 = 0.00794 - 0.005 -->
                  <inertial pos="0.05 0 0" mass="2" diaginertia="0.0041 0.00294 0.00294"/>
                  <body name="a2_link7" pos="0.1 0 0">
                    <joint name="a2_j7" type="hinge" axis="0 0 1"/>
                    <!-- c = [0 0 -0.9]/6 = [0 0 -0.15]; central x, y = 0.1838 - 6 * 0.15^2 = 0.1838 - 0.135 -->
                    <inertial pos="0 0 -0.15" mass="6" diaginertia="0.0488 0.0488 0.0123"/>
                    <!-- r_{7,8}: the tool point; its frame is link 7's, translated -->
                    <site name="a2_tool" pos="0 0 -0.3"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <!-- Arm 3: joint 1 at p_3 (Table 1), mount frame = base frame rotated about base x by -240 deg. -->
      <body name="a3_link1" pos="0.65 -0.6 -0.3464" axisangle="1 0 0 -240">
        <joint name="a3_j1" type="hinge" axis="0 0 1"/>
        <!-- c = S/m = [0 0 0.25]/5 = [0 0 0.05]; central = diag(0.01979, 0.01979, 0.01025) - 5 * 0.05^2 on x, y -->
        <inertial pos="0 0 0.05" mass="5" diaginertia="0.00729 0.00729 0.01025"/>
        <body name="a3_link2" pos="0.12 0 0.1">
          <joint name="a3_j2" type="hinge" axis="0 -1 0"/>
          <!-- c = [12.5 0 0]/25 = [0.5 0 0]; central = diag(0.0513, 11.036, 11.036) - 25 * 0.5^2 on y, z -->
          <inertial pos="0.5 0 0" mass="25" diaginertia="0.0513 4.786 4.786"/>
          <body name="a3_link3" pos="1 0 0.12">
            <joint name="a3_j3" type="hinge" axis="0 -1 0"/>
            <!-- c = [14.375 0 0]/25 = [0.575 0 0]; central y, z = 11.036 - 25 * 0.575^2 = 11.036 - 8.265625 -->
            <inertial pos="0.575 0 0" mass="25" diaginertia="0.0513 2.770375 2.770375"/>
            <body name="a3_link4" pos="1.15 0 0.12">
              <joint name="a3_j4" type="hinge" axis="0 -1 0"/>
              <!-- c = [0.2625 0 0]/3.5 = [0.075 0 0]; central y, z = 0.0294 - 3.5 * 0.075^2 = 0.0294 - 0.0196875 -->
              <inertial pos="0.075 0 0" mass="3.5" diaginertia="0.0107 0.0097125 0.0097125"/>
              <body name="a3_link5" pos="0.15 0 0">
                <joint name="a3_j5" type="hinge" axis="0 0 1"/>
                <!-- as link 4 -->
                <inertial pos="0.075 0 0" mass="3.5" diaginertia="0.0107 0.0097125 0.0097125"/>
                <body name="a3_link6" pos="0.1 0 0">
                  <joint name="a3_j6" type="hinge" axis="1 0 0"/>
                  <!-- c = [0.1 0 0]/2 = [0.05 0 0]; central y, z = 0.00794 - 2 * 0.05^2 = 0.00794 - 0.005 -->
                  <inertial pos="0.05 0 0" mass="2" diaginertia="0.0041 0.00294 0.00294"/>
                  <body name="a3_link7" pos="0.1 0 0">
                    <joint name="a3_j7" type="hinge" axis="0 0 1"/>
                    <!-- c = [0 0 -0.9]/6 = [0 0 -0.15]; central x, y = 0.1838 - 6 * 0.15^2 = 0.1838 - 0.135 -->
                    <inertial pos="0 0 -0.15" mass="6" diaginertia="0.0488 0.0488 0.0123"/>
                    <!-- r_{7,8}: the tool point; its frame is link 7's, translated -->
                    <site name="a3_tool" pos="0 0 -0.3"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
