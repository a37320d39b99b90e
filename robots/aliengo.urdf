<?xml version="1.0" encoding="utf-8"?>
<!--
  cojump robot description: Unitree Aliengo (launcher in the paper's simulation / ablations).
  Written by hand for cojump from the numbers in shared/robots/reference/PARAMETERS.md, section 3:
  source ROS-AL (unitreerobotics/unitree_ros robots/aliengo_description/urdf/aliengo.urdf @fc15975)
  for masses, COMs, full inertias, geometry, rotors, velocity and effort limits; source SDK-AL
  (unitree_legged_sdk include/unitree_legged_sdk/aliengo_const.h @88fc207) for position limits.
  Our own clean file, not a copy; ROS-AL was only read for inertia off-diagonals, mirroring signs
  and rotor placements / inertias.

  Choices:
  - Position limits: hardware SDK-AL values as revolute limits on all joints (ROS-AL's thigh is
    "continuous"; we want limits). The same ranges on all four legs, as the SDK and HIMLoco apply
    them (the asymmetric hip range is not mirrored for right legs):
      hip   -0.873 .. 1.047 rad, 20 rad/s, 35.278 N m
      thigh -0.524 .. 3.927 rad, 20 rad/s, 35.278 N m
      calf  -2.775 .. -0.611 rad, 15.89 rad/s, 44.4 N m
    (velocity / effort: ROS-AL; HIMLoco's 44 / 44 / 55 N m not used).
  - Rotor masses kept as separate fixed links (no collision), so the loader's fixed-link merging
    is exercised: X_hip_rotor (0.146 kg) fixed to the trunk at (+-0.139985, +-0.051, 0), + front / left;
    X_thigh_rotor (0.146 kg) fixed to X_hip at (0, +-0.0298, 0), + on left legs (outboard);
    X_calf_rotor (0.132 kg) fixed to X_thigh at (0, -+0.0997, 0), - on left legs (inboard); rotor inertias
    diagonal as in ROS-AL.
  Total robot mass 24.936 kg incl. rotors (PARAMETERS.md 24.937 includes ROS-AL's 0.001 kg
  imu_link, omitted here), plus the 3 kg board = 27.936 kg.

  Geometry: hip joint (+-0.2407, +-0.051, 0); thigh joint (0, +-0.0868, 0) from hip;
  thigh = calf = 0.25 m; foot frame at (0, 0, -0.25) in the calf frame.
  Mirroring (PARAMETERS.md values are FR): left legs mirror COM y and ixy, iyz of hip and thigh;
  rear hips additionally mirror COM x and ixy, ixz. The calf COM / inertia is identical on all
  four legs, exactly as in ROS-AL (same calf part on both sides).

  Collision, primitives only (no meshes, no visuals, none on rotors): trunk box
  0.647 x 0.15 x 0.112; hip cylinder r 0.046 L 0.0418 along y at (0, +-0.083, 0), + on left
  legs; thigh box 0.25 x 0.0374 x 0.043 and calf box 0.25 x 0.0208 x 0.016 centred at
  z = -0.125, long axis along the link; foot sphere r 0.0265 at the foot origin.
  Board (launcher): link "board" on fixed joint "board_joint" to the trunk, a lightweight
  plywood approximation of the paper's "0.8 m x 0.6 m wooden platform" (PAPER l.424): uniform
  box 0.8 x 0.6 x 0.02 m, 3 kg, centred at (0, 0, 0.066) so its underside sits on top of the
  trunk collision box; inertia of a uniform box: ixx 0.0901, iyy 0.1601, izz 0.25.
  Left out on purpose: ROS-AL's dummy "base" root link, imu_link, Gazebo / transmission tags.
  Joint dynamics: every joint carries <dynamics damping="0.0" friction="0.0"/> as explicit
  zeros. The real damping / friction (and rotor armature) values are unknown; simulators that
  need them must set them elsewhere (e.g. the MJCF files use damping, armature 0.01, frictionloss 0.2).
-->
<robot name="aliengo">

  <link name="trunk">
    <inertial>
      <origin xyz="0.008811 0.003839 0.000273" rpy="0 0 0"/>
      <mass value="11.644"/>
      <inertia ixx="0.051944892" ixy="0.001703617" ixz="0.000235941" iyy="0.24693924" iyz="0.000119783" izz="0.270948307"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.647 0.15 0.112"/></geometry>
    </collision>
  </link>
  <joint name="board_joint" type="fixed">
    <parent link="trunk"/>
    <child link="board"/>
    <origin xyz="0 0 0.066" rpy="0 0 0"/>
  </joint>
  <!-- launcher board: uniform box 0.8 0.6 0.02 m, 3 kg; underside on top of trunk box -->
  <link name="board">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0901" ixy="0" ixz="0" iyy="0.1601" iyz="0" izz="0.25"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 0.6 0.02"/></geometry>
    </collision>
  </link>

  <!-- ===================== FL leg ===================== -->
  <joint name="FL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <origin xyz="0.2407 0.051 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.873" upper="1.047" effort="35.278" velocity="20"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.022191 0.015144 -1.5e-05" rpy="0 0 0"/>
      <mass value="1.993"/>
      <inertia ixx="0.002446735" ixy="-0.00059805" ixz="1.945e-06" iyy="0.003925876" iyz="1.284e-06" izz="0.004148145"/>
    </inertial>
    <collision>
      <origin xyz="0 0.083 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.0418"/></geometry>
    </collision>
  </link>
  <joint name="FL_hip_rotor_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="FL_hip_rotor"/>
    <origin xyz="0.139985 0.051 0" rpy="0 0 0"/>
  </joint>
  <link name="FL_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="0.000138702" ixy="0" ixz="0" iyy="8.3352e-05" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <origin xyz="0 0.0868 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="35.278" velocity="20"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.005607 -0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>
      <inertia ixx="0.004173855" ixy="1.0284e-05" ixz="-0.000318874" iyy="0.004343802" iyz="0.000109233" izz="0.000340136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.25 0.0374 0.043"/></geometry>
    </collision>
  </link>
  <joint name="FL_thigh_rotor_fixed" type="fixed">
    <parent link="FL_hip"/>
    <child link="FL_thigh_rotor"/>
    <origin xyz="0 0.0298 0" rpy="0 0 0"/>
  </joint>
  <link name="FL_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="8.3352e-05" ixy="0" ixz="0" iyy="0.000138702" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="44.4" velocity="15.89"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <joint name="FL_calf_rotor_fixed" type="fixed">
    <parent link="FL_thigh"/>
    <child link="FL_calf_rotor"/>
    <origin xyz="0 -0.0997 0" rpy="0 0 0"/>
  </joint>
  <link name="FL_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="0.000145463" ixy="0" ixz="0" iyy="0.000133031" iyz="0" izz="0.000145463"/>
    </inertial>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="FL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>

  <!-- ===================== FR leg ===================== -->
  <joint name="FR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <origin xyz="0.2407 -0.051 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.873" upper="1.047" effort="35.278" velocity="20"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.022191 -0.015144 -1.5e-05" rpy="0 0 0"/>
      <mass value="1.993"/>
      <inertia ixx="0.002446735" ixy="0.00059805" ixz="1.945e-06" iyy="0.003925876" iyz="-1.284e-06" izz="0.004148145"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.083 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.0418"/></geometry>
    </collision>
  </link>
  <joint name="FR_hip_rotor_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="FR_hip_rotor"/>
    <origin xyz="0.139985 -0.051 0" rpy="0 0 0"/>
  </joint>
  <link name="FR_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="0.000138702" ixy="0" ixz="0" iyy="8.3352e-05" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <origin xyz="0 -0.0868 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="35.278" velocity="20"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.005607 0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>
      <inertia ixx="0.004173855" ixy="-1.0284e-05" ixz="-0.000318874" iyy="0.004343802" iyz="-0.000109233" izz="0.000340136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.25 0.0374 0.043"/></geometry>
    </collision>
  </link>
  <joint name="FR_thigh_rotor_fixed" type="fixed">
    <parent link="FR_hip"/>
    <child link="FR_thigh_rotor"/>
    <origin xyz="0 -0.0298 0" rpy="0 0 0"/>
  </joint>
  <link name="FR_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="8.3352e-05" ixy="0" ixz="0" iyy="0.000138702" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="44.4" velocity="15.89"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <joint name="FR_calf_rotor_fixed" type="fixed">
    <parent link="FR_thigh"/>
    <child link="FR_calf_rotor"/>
    <origin xyz="0 0.0997 0" rpy="0 0 0"/>
  </joint>
  <link name="FR_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="0.000145463" ixy="0" ixz="0" iyy="0.000133031" iyz="0" izz="0.000145463"/>
    </inertial>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="FR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>

  <!-- ===================== RL leg ===================== -->
  <joint name="RL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <origin xyz="-0.2407 0.051 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.873" upper="1.047" effort="35.278" velocity="20"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.022191 0.015144 -1.5e-05" rpy="0 0 0"/>
      <mass value="1.993"/>
      <inertia ixx="0.002446735" ixy="0.00059805" ixz="-1.945e-06" iyy="0.003925876" iyz="1.284e-06" izz="0.004148145"/>
    </inertial>
    <collision>
      <origin xyz="0 0.083 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.0418"/></geometry>
    </collision>
  </link>
  <joint name="RL_hip_rotor_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="RL_hip_rotor"/>
    <origin xyz="-0.139985 0.051 0" rpy="0 0 0"/>
  </joint>
  <link name="RL_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="0.000138702" ixy="0" ixz="0" iyy="8.3352e-05" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <origin xyz="0 0.0868 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="35.278" velocity="20"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.005607 -0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>
      <inertia ixx="0.004173855" ixy="1.0284e-05" ixz="-0.000318874" iyy="0.004343802" iyz="0.000109233" izz="0.000340136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.25 0.0374 0.043"/></geometry>
    </collision>
  </link>
  <joint name="RL_thigh_rotor_fixed" type="fixed">
    <parent link="RL_hip"/>
    <child link="RL_thigh_rotor"/>
    <origin xyz="0 0.0298 0" rpy="0 0 0"/>
  </joint>
  <link name="RL_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="8.3352e-05" ixy="0" ixz="0" iyy="0.000138702" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="44.4" velocity="15.89"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <joint name="RL_calf_rotor_fixed" type="fixed">
    <parent link="RL_thigh"/>
    <child link="RL_calf_rotor"/>
    <origin xyz="0 -0.0997 0" rpy="0 0 0"/>
  </joint>
  <link name="RL_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="0.000145463" ixy="0" ixz="0" iyy="0.000133031" iyz="0" izz="0.000145463"/>
    </inertial>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="RL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>

  <!-- ===================== RR leg ===================== -->
  <joint name="RR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <origin xyz="-0.2407 -0.051 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.873" upper="1.047" effort="35.278" velocity="20"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.022191 -0.015144 -1.5e-05" rpy="0 0 0"/>
      <mass value="1.993"/>
      <inertia ixx="0.002446735" ixy="-0.00059805" ixz="-1.945e-06" iyy="0.003925876" iyz="-1.284e-06" izz="0.004148145"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.083 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.0418"/></geometry>
    </collision>
  </link>
  <joint name="RR_hip_rotor_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="RR_hip_rotor"/>
    <origin xyz="-0.139985 -0.051 0" rpy="0 0 0"/>
  </joint>
  <link name="RR_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="0.000138702" ixy="0" ixz="0" iyy="8.3352e-05" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <origin xyz="0 -0.0868 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="35.278" velocity="20"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.005607 0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>
      <inertia ixx="0.004173855" ixy="-1.0284e-05" ixz="-0.000318874" iyy="0.004343802" iyz="-0.000109233" izz="0.000340136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.25 0.0374 0.043"/></geometry>
    </collision>
  </link>
  <joint name="RR_thigh_rotor_fixed" type="fixed">
    <parent link="RR_hip"/>
    <child link="RR_thigh_rotor"/>
    <origin xyz="0 -0.0298 0" rpy="0 0 0"/>
  </joint>
  <link name="RR_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.146"/>
      <inertia ixx="8.3352e-05" ixy="0" ixz="0" iyy="0.000138702" iyz="0" izz="8.3352e-05"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="44.4" velocity="15.89"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <joint name="RR_calf_rotor_fixed" type="fixed">
    <parent link="RR_thigh"/>
    <child link="RR_calf_rotor"/>
    <origin xyz="0 0.0997 0" rpy="0 0 0"/>
  </joint>
  <link name="RR_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="0.000145463" ixy="0" ixz="0" iyy="0.000133031" iyz="0" izz="0.000145463"/>
    </inertial>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="RR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>
    </collision>
  </link>
</robot>
