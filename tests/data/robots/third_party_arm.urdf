<?xml version="1.0"?>
<!-- A third-party-style 5-joint arm, written by hand the way vendors write
     them (not by the workbench's exporter): joint origins with non-zero rpy,
     off-diagonal inertias in inertial frames rotated away from the link
     frames, fixed links inside the chain (an elbow housing that carries the
     next joint, a camera on the forearm, a flange and tool frame), a mesh
     collision, a non-unit axis, a continuous joint, and tags the workbench
     ignores (transmission, gazebo). Used by tests/core/test_urdf_import.cpp
     and test_mujoco_urdf_import.cpp (MuJoCo loads the same file). -->
<robot name="acme_arm">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true"/>
  </mujoco>
  <material name="orange"><color rgba="1 0.5 0 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.02"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.08"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0.01 -0.02 0.12" rpy="0.05 -0.03 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.2"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0.002 0.011 0.06" rpy="0.3 -0.2 0.7"/>
      <mass value="3.1"/>
      <inertia ixx="0.021" ixy="0.0012" ixz="-0.0008" iyy="0.018" iyz="0.0005" izz="0.009"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0.03 0 0.11" rpy="1.5707963267948966 0.1 -0.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.4" effort="80" velocity="2.2"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0.21 0.004 -0.012" rpy="-0.4 0.25 0.1"/>
      <mass value="4.7"/>
      <inertia ixx="0.011" ixy="-0.0021" ixz="0.0013" iyy="0.094" iyz="0.0009" izz="0.096"/>
    </inertial>
    <collision>
      <origin xyz="0.21 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.42"/></geometry>
    </collision>
  </link>

  <!-- The elbow housing is bolted to the upper arm; it carries the elbow joint. -->
  <joint name="elbow_housing_mount" type="fixed">
    <parent link="upper_arm_link"/>
    <child link="elbow_housing"/>
    <origin xyz="0.42 0.01 0" rpy="0.2 -0.1 0.35"/>
  </joint>
  <link name="elbow_housing">
    <inertial>
      <origin xyz="0.01 -0.005 0.02" rpy="0.6 0.1 -0.3"/>
      <mass value="1.3"/>
      <inertia ixx="0.0031" ixy="0.0004" ixz="-0.0002" iyy="0.0027" iyz="0.0003" izz="0.0022"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.02" rpy="0.1 0.2 0.3"/>
      <geometry><box size="0.1 0.08 0.06"/></geometry>
    </collision>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="elbow_housing"/>
    <child link="forearm_link"/>
    <origin xyz="0.04 0 0.03" rpy="-0.3 0.15 0.05"/>
    <axis xyz="0 1 0.2"/>
    <limit lower="-2.6" upper="2.6" effort="40" velocity="3.0"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0.16 -0.006 0.008" rpy="0.15 0.45 -0.25"/>
      <mass value="2.4"/>
      <inertia ixx="0.0042" ixy="0.0011" ixz="-0.0006" iyy="0.041" iyz="-0.0004" izz="0.039"/>
    </inertial>
    <collision>
      <origin xyz="0.16 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://acme_description/meshes/forearm.stl" scale="1 1 1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.32 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>

  <!-- A camera fixed on the forearm, off the chain. -->
  <joint name="camera_mount" type="fixed">
    <parent link="forearm_link"/>
    <child link="camera_link"/>
    <origin xyz="0.12 0.05 0.03" rpy="0 -0.5 1.2"/>
  </joint>
  <link name="camera_link">
    <inertial>
      <origin xyz="0.005 0 0.01" rpy="0.2 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00021" ixy="0.00002" ixz="0" iyy="0.00018" iyz="-0.00001" izz="0.00012"/>
    </inertial>
  </link>

  <joint name="wrist_roll" type="continuous">
    <parent link="forearm_link"/>
    <child link="wrist_link"/>
    <origin xyz="0.34 0.002 -0.003" rpy="0.02 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="15" velocity="4.0"/>
  </joint>
  <link name="wrist_link">
    <inertial>
      <origin xyz="0.001 0.002 0.035" rpy="-0.7 0.3 0.9"/>
      <mass value="0.9"/>
      <inertia ixx="0.0011" ixy="0.00013" ixz="0.00007" iyy="0.0010" iyz="-0.00009" izz="0.0006"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.07"/></geometry>
    </collision>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_link"/>
    <child link="hand_link"/>
    <origin xyz="0 0 0.07" rpy="-1.5707963267948966 0 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="15" velocity="4.0"/>
  </joint>
  <link name="hand_link">
    <inertial>
      <origin xyz="0.003 -0.001 0.05" rpy="0.5 -0.6 0.2"/>
      <mass value="0.6"/>
      <inertia ixx="0.00072" ixy="-0.00008" ixz="0.00005" iyy="0.00065" iyz="0.00004" izz="0.00031"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.05" rpy="0.3 0 0"/>
      <geometry><box size="0.06 0.05 0.1"/></geometry>
    </collision>
  </link>

  <joint name="flange_joint" type="fixed">
    <parent link="hand_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.785"/>
  </joint>
  <link name="flange"/>
  <joint name="tool_joint" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0.01 0 0.04" rpy="0.1 0.2 0"/>
  </joint>
  <link name="tool0"/>

  <transmission name="shoulder_pan_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder_pan"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="shoulder_pan_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="forearm_link"><material>Gazebo/Orange</material></gazebo>
</robot>
