<?xml version="1.0"?>
<!-- A generic parallel-jaw gripper. The base link's frame is the finger mount plane (see
     docs/frames.md); the two prismatic joints move the fingers along x towards each other.
     Each joint's limit is that finroke is their sum) and its effort is the
     grip force in N. Scenarios override stroke_mm / force_n where their task needs it. -->
<robot name="parallel_gripper">
  <link name="base">
    <inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="finger_left">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="finger_right">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="base"/><child link="base"/><child link="finger_left"/>
materia 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.01" effort="50" velocity="0.1"/>
  </joint>
</robot>
