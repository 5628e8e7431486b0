<?xml version="1.0"?>
<!-- Test model: heavy base, hips and thighs; light calves with known inertia. -->
<robot name="heavy_quadruped">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial><collision><geometry><box size="0.4 0.1 0.1"/></geometry></collision></link>
  <link name="FR_hip"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial></link>
  <joint name="FR_hip_joint" type="revolute"><origin xyz="0.2 -0.05 0"/><parent link="base"/><child link="FR_hip"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="100" velocity="30"/></joint>
  <link name="FR_thigh"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial></link>
  <joint name="FR_thigh_joint" type="revolute"><origin xyz="0 -0.1 0"/><parent link="FR_hip"/><child link="FR_thigh"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="30"/></joint>
  <link name="FR_calf"><inertial><origin xyz="0 0 -0.1"/><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/></inertial><collision><origin xyz="0 0 -0.2"/><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="FR_calf_joint" type="revolute"><origin xyz="0 0 -0.2"/><parent link="FR_thigh"/><child link="FR_calf"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="30"/></joint>
  <link name="FL_hip"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial></link>
  <joint name="FL_hip_joint" type="revolute"><origin xyz="0.2 0.05 0"/><parent link="base"/><child link="FL_hip"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="100" velocity="30"/></joint>
  <link name="FL_thigh"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial></link>
  <joint name="FL_thigh_joint" type="revolute"><origin xyz="0 0.1 0"/><parent link="FL_hip"/><child link="FL_thigh"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="30"/></joint>
  <link name="FL_calf"><inertial><origin xyz="0 0 -0.1"/><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/></inertial><collision><origin xyz="0 0 -0.2"/><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="FL_calf_joint" type="revolute"><origin xyz="0 0 -0.2"/><parent link="FL_thigh"/><child link="FL_calf"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="30"/></joint>
  <link name="RR_hip"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial></link>
  <joint name="RR_hip_joint" type="revolute"><origin xyz="-0.2 -0.05 0"/><parent link="base"/><child link="RR_hip"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="100" velocity="30"/></joint>
  <link name="RR_thigh"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial></link>
  <joint name="RR_thigh_joint" type="revolute"><origin xyz="0 -0.1 0"/><parent link="RR_hip"/><child link="RR_thigh"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="30"/></joint>
  <link name="RR_calf"><inertial><origin xyz="0 0 -0.1"/><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/></inertial><collision><origin xyz="0 0 -0.2"/><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="RR_calf_joint" type="revolute"><origin xyz="0 0 -0.2"/><parent link="RR_thigh"/><child link="RR_calf"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="30"/></joint>
  <link name="RL_hip"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial></link>
  <joint name="RL_hip_joint" type="revolute"><origin xyz="-0.2 0.05 0"/><parent link="base"/><child link="RL_hip"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="100" velocity="30"/></joint>
  <link name="RL_thigh"><inertial><origin xyz="0 0 0"/><mass value="10000.0"/><inertia ixx="1000.0" ixy="0" ixz="0" iyy="1000.0" iyz="0" izz="1000.0"/></inertial></link>
  <joint name="RL_thigh_joint" type="revolute"><origin xyz="0 0.1 0"/><parent link="RL_hip"/><child link="RL_thigh"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="30"/></joint>
  <link name="RL_calf"><inertial><origin xyz="0 0 -0.1"/><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0001"/></inertial><collision><origin xyz="0 0 -0.2"/><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="RL_calf_joint" type="revolute"><origin xyz="0 0 -0.2"/><parent link="RL_thigh"/><child link="RL_calf"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="30"/></joint>
</robot>
