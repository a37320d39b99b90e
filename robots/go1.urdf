<?xml version="1.0" encoding="utf-8"?>
<!--
  cojump robot description: Unitree Go1 (jumper).
  Written by hand for cojump from the numbers in shared/robots/reference/PARAMETERS.md, section 1,
  column WTW-GO1 (Improbable-AI/walk-these-ways resources/robots/go1/urdf/go1.urdf @6ef280d).
  This is our own clean file, not a copy; the reference URDF was only read for the inertia
  off-diagonals and the left/right and front/rear mirroring signs.

  Choice: WTW-GO1 (the older Go1 model the RL community trains on: walk-these-ways, HIMLoco),
  not ROS-GO1 (current Unitree model, 13.101 kg with 12 rotor links). Masses, COMs and full
  inertias (incl. off-diagonals), position / velocity / effort limits all from WTW-GO1:
    hip   +-0.802851 rad (46 deg), 50 rad/s, 33.5 N m
    thigh -1.047198 .. 4.188790 rad, 28 rad/s, 33.5 N m
    calf  -2.696534 .. -0.916298 rad, 28 rad/s, 33.5 N m
  Total mass 11.3089 kg (PARAMETERS.md 11.310 includes WTW's 0.001 kg imu_link, omitted here).

  Geometry: hip joint (+-0.1881, +-0.04675, 0) from trunk centre; thigh joint (0, +-0.08, 0) from
  hip; thigh = calf = 0.213 m; foot frame at (0, 0, -0.213) in the calf frame.
  Mirroring (values in PARAMETERS.md are for FR): left legs mirror COM y and ixy, iyz of hip and
  thigh; rear hips additionally mirror COM x and ixy, ixz. The calf COM / inertia is identical
  on all four legs, exactly as in WTW-GO1 (same calf part on both sides).

  Collision, primitives only (no meshes, no visuals): trunk box 0.3762 x 0.0935 x 0.114; hip
  cylinder r 0.046 L 0.04 along y at (0, +-0.045, 0), + on left legs (WTW-GO1 placement;
  ROS-GO1 has +-0.08);
  thigh box 0.213 x 0.0245 x 0.034 and calf box 0.213 x 0.016 x 0.016 centred at z = -0.1065,
  long axis along the link; foot sphere r 0.02 at the foot origin.
  Left out on purpose: WTW's dummy "base" root link, imu_link, thigh_shoulder links (their
  collision is commented out in WTW), and the Isaac Gym dont_collapse attribute.
  Joint dynamics: every joint carries <dynamics damping="0.0" friction="0.0"/> as explicit
  zeros. The real damping / friction (and rotor armature) values are unknown; simulators that
  need them must set them elsewhere (e.g. the MJCF files use damping, armature 0.01, frictionloss 0.2).
-->
<robot name="go1">

  <link name="trunk">
    <inertial>
      <origin xyz="0.011611 0.004437 0.000108" rpy="0 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.016130741919" ixy="0.000593180607" ixz="7.324662e-06" iyy="0.036507810812" iyz="2.0969537e-05" izz="0.044693872053"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3762 0.0935 0.114"/></geometry>
    </collision>
  </link>

  <!-- ===================== FL leg ===================== -->
  <joint name="FL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <origin xyz="0.1881 0.04675 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851455917" upper="0.802851455917" effort="33.5" velocity="50"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.00541 -0.00074 6e-06" rpy="0 0 0"/>
      <mass value="0.510299"/>
      <inertia ixx="0.00030528937" ixy="-7.788013e-06" ixz="2.2016e-07" iyy="0.000590894859" iyz="-1.7175e-08" izz="0.000396594572"/>
    </inertial>
    <collision>
      <origin xyz="0 0.045 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975512" upper="4.18879020479" effort="33.5" velocity="28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.003468 -0.018947 -0.032736" rpy="0 0 0"/>
      <mass value="0.898919"/>
      <inertia ixx="0.005395867678" ixy="1.02809e-07" ixz="0.000337529085" iyy="0.005142451046" iyz="-5.816563e-06" izz="0.00102478732"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </collision>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653369433" upper="-0.916297857297" effort="33.5" velocity="28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.006286 0.001307 -0.122269" rpy="0 0 0"/>
      <mass value="0.158015"/>
      <inertia ixx="0.003607648222" ixy="1.494971e-06" ixz="-0.000132778525" iyy="0.003626771492" iyz="-2.8638535e-05" izz="3.5148003e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.016 0.016"/></geometry>
    </collision>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
  </joint>
  <link name="FL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>

  <!-- ===================== FR leg ===================== -->
  <joint name="FR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <origin xyz="0.1881 -0.04675 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851455917" upper="0.802851455917" effort="33.5" velocity="50"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.00541 0.00074 6e-06" rpy="0 0 0"/>
      <mass value="0.510299"/>
      <inertia ixx="0.00030528937" ixy="7.788013e-06" ixz="2.2016e-07" iyy="0.000590894859" iyz="1.7175e-08" izz="0.000396594572"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.045 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <origin xyz="0 -0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975512" upper="4.18879020479" effort="33.5" velocity="28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.003468 0.018947 -0.032736" rpy="0 0 0"/>
      <mass value="0.898919"/>
      <inertia ixx="0.005395867678" ixy="-1.02809e-07" ixz="0.000337529085" iyy="0.005142451046" iyz="5.816563e-06" izz="0.00102478732"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </collision>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653369433" upper="-0.916297857297" effort="33.5" velocity="28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.006286 0.001307 -0.122269" rpy="0 0 0"/>
      <mass value="0.158015"/>
      <inertia ixx="0.003607648222" ixy="1.494971e-06" ixz="-0.000132778525" iyy="0.003626771492" iyz="-2.8638535e-05" izz="3.5148003e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.016 0.016"/></geometry>
    </collision>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
  </joint>
  <link name="FR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>

  <!-- ===================== RL leg ===================== -->
  <joint name="RL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <origin xyz="-0.1881 0.04675 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851455917" upper="0.802851455917" effort="33.5" velocity="50"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.00541 -0.00074 6e-06" rpy="0 0 0"/>
      <mass value="0.510299"/>
      <inertia ixx="0.00030528937" ixy="7.788013e-06" ixz="-2.2016e-07" iyy="0.000590894859" iyz="-1.7175e-08" izz="0.000396594572"/>
    </inertial>
    <collision>
      <origin xyz="0 0.045 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975512" upper="4.18879020479" effort="33.5" velocity="28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.003468 -0.018947 -0.032736" rpy="0 0 0"/>
      <mass value="0.898919"/>
      <inertia ixx="0.005395867678" ixy="1.02809e-07" ixz="0.000337529085" iyy="0.005142451046" iyz="-5.816563e-06" izz="0.00102478732"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </collision>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653369433" upper="-0.916297857297" effort="33.5" velocity="28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.006286 0.001307 -0.122269" rpy="0 0 0"/>
      <mass value="0.158015"/>
      <inertia ixx="0.003607648222" ixy="1.494971e-06" ixz="-0.000132778525" iyy="0.003626771492" iyz="-2.8638535e-05" izz="3.5148003e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.016 0.016"/></geometry>
    </collision>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
  </joint>
  <link name="RL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>

  <!-- ===================== RR leg ===================== -->
  <joint name="RR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <origin xyz="-0.1881 -0.04675 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851455917" upper="0.802851455917" effort="33.5" velocity="50"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.00541 0.00074 6e-06" rpy="0 0 0"/>
      <mass value="0.510299"/>
      <inertia ixx="0.00030528937" ixy="-7.788013e-06" ixz="-2.2016e-07" iyy="0.000590894859" iyz="1.7175e-08" izz="0.000396594572"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.045 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <origin xyz="0 -0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975512" upper="4.18879020479" effort="33.5" velocity="28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.003468 0.018947 -0.032736" rpy="0 0 0"/>
      <mass value="0.898919"/>
      <inertia ixx="0.005395867678" ixy="-1.02809e-07" ixz="0.000337529085" iyy="0.005142451046" iyz="5.816563e-06" izz="0.00102478732"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </collision>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653369433" upper="-0.916297857297" effort="33.5" velocity="28"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.006286 0.001307 -0.122269" rpy="0 0 0"/>
      <mass value="0.158015"/>
      <inertia ixx="0.003607648222" ixy="1.494971e-06" ixz="-0.000132778525" iyy="0.003626771492" iyz="-2.8638535e-05" izz="3.5148003e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.016 0.016"/></geometry>
    </collision>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
  </joint>
  <link name="RR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
</robot>
