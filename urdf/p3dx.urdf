<?xml version="1.0"?>
<!-- Pioneer 3-DX for rviz. The simulator's physics uses the same dimensions
     (robot/* parameters); it publishes odom -> base_link and
     base_link -> velodyne itself, and joint_states for the wheels. -->
<robot name="p3dx">
  <material name="red"><color rgba="0.75 0.1 0.1 1"/></material>
  <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="-0.05 0 0.1675"/>
      <geometry><box size="0.455 0.381 0.2"/></geometry>
      <material name="red"/>
    </visual>
    <!-- The Velodyne on its mast; its frame comes from the simulator's lidar/mount_* parameters. -->
    <visual>
      <origin xyz="0 0 0.3"/>
      <geometry><cylinder radius="0.05" length="0.07"/></geometry>
      <material name="black"/>
    </visual>
    <visual>
      <origin xyz="-0.2175 0 0.04"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <link name="left_wheel">
    <visual>
      <origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.05"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.165 0.0975"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="right_wheel">
    <visual>
      <origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.05"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.165 0.0975"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
