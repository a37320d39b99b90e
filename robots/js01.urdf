<?xml version="1.0" encoding="utf-8"?>
<!--
  cojump robot description: EngineAI Js01 (launcher in the paper's hardware run).

  APPROXIMATION of an unpublished robot: Unitree Aliengo geometrically scaled by s = 1.534 to
  ~90 kg (PARAMETERS.md section 5), efforts set to hip/thigh 200, calf 300 N m; not a published model.

  No public URDF, spec sheet, leg lengths or joint-limit table of the Js01 exists (PARAMETERS.md
  section 5); the only public facts are from the Co-jump paper: mass approx. 90 kg (l.424), a
  0.8 m x 0.6 m wooden platform on the trunk (l.424), calf peak torque approx. 270 N m near its
  limit (l.460), policy fine-tuned from Aliengo (l.282, l.502).
  Derivation: cojump's aliengo.urdf (ROS-AL masses / inertias / geometry with SDK-AL position
  limits, see that file) scaled with s = 1.534 (mass 24.936 kg -> 90 kg, constant density):
    lengths (joint offsets, COMs, collision sizes, rotor placements, foot radius) x s,
    masses x s^3 = 3.60974, inertias x s^5 = 8.49428, velocity limits x s^-0.5 = 0.807397,
    position limits unchanged (angles). Rotor links are kept and scaled the same way.
    hip   -0.873 .. 1.047 rad, 16.1479 rad/s, 200 N m
    thigh -0.524 .. 3.927 rad, 16.1479 rad/s, 200 N m
    calf  -2.775 .. -0.611 rad, 12.8295 rad/s, 300 N m
  Efforts are set explicitly (PARAMETERS.md section 5 recommendation) rather than scaled by s^4
  (which would give 195 / 195 / 246 N m), because the paper's 270 N m calf peak is said to be near
  the limit. Mass distribution, leg lengths, joint limits and actuator speeds of the real Js01
  are unknown.
  Total robot mass 90.0125 kg incl. rotors, plus the 4 kg board = 94.0125 kg.

  Geometry (derived): hip joint (+-0.369234, +-0.078234, 0); thigh joint
  (0, +-0.133151, 0) from hip; thigh = calf = 0.3835 m; foot radius 0.040651 m;
  trunk box 0.992498 x 0.2301 x 0.171808 m, trunk mass 42.0318 kg.
  Mirroring and collision layout as in aliengo.urdf (primitives only, none on rotors).
  Board (launcher): link "board" on fixed joint "board_joint" to the trunk, a lightweight
  plywood approximation of the paper's "0.8 m x 0.6 m wooden platform" (PAPER l.424): uniform
  box 0.8 x 0.6 x 0.02 m, 4 kg, centred at (0, 0, 0.095904) so its underside sits on top of the
  trunk collision box; inertia of a uniform box: ixx 0.120133, iyy 0.213467, izz 0.333333.
  The board is not scaled (the paper's platform dimensions are for this robot).
  Joint dynamics: every joint carries <dynamics damping="0.0" friction="0.0"/> as explicit
  zeros. The real damping / friction (and rotor armature) values are unknown; simulators that
  need them must set them elsewhere (e.g. the MJCF files use damping, armature 0.01, frictionloss 0.2).
-->
<robot name="js01">

  <link name="trunk">
    <inertial>
      <origin xyz="0.013516074 0.005889026 0.000418782" rpy="0 0 0"/>
      <mass value="42.0318277438"/>
      <inertia ixx="0.441234686189" ixy="0.0144710073202" ixz="0.0020041499575" iyy="2.09757213604" iyz="0.00101747086924" izz="2.30151197951"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.992498 0.2301 0.171808"/></geometry>
    </collision>
  </link>
  <joint name="board_joint" type="fixed">
    <parent link="trunk"/>
    <child link="board"/>
    <origin xyz="0 0 0.095904" rpy="0 0 0"/>
  </joint>
  <!-- launcher board: uniform box 0.8 0.6 0.02 m, 4 kg; underside on top of trunk box -->
  <link name="board">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.120133333333" ixy="0" ixz="0" iyy="0.213466666667" iyz="0" izz="0.333333333333"/>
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
    <origin xyz="0.3692338 0.078234 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.873" upper="1.047" effort="200" velocity="16.14794702"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.034040994 0.023230896 -2.301e-05" rpy="0 0 0"/>
      <mass value="7.19421441887"/>
      <inertia ixx="0.0207832629609" ixy="-0.00508000679018" ixz="1.65213831735e-05" iyy="0.0333475072944" iyz="1.09066611798e-05" izz="0.0352355233954"/>
    </inertial>
    <collision>
      <origin xyz="0 0.127322 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.070564" length="0.0641212"/></geometry>
    </collision>
  </link>
  <joint name="FL_hip_rotor_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="FL_hip_rotor"/>
    <origin xyz="0.21473699 0.078234 0" rpy="0 0 0"/>
  </joint>
  <link name="FL_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.527022230384"/>
      <inertia ixx="0.00117817423595" ixy="0" ixz="0" iyy="0.000708015593972" iyz="0" izz="0.000708015593972"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <origin xyz="0 0.1331512 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="200" velocity="16.14794702"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.008601138 -0.005947318 -0.073937266" rpy="0 0 0"/>
      <mass value="2.30662469326"/>
      <inertia ixx="0.0354539114476" ixy="8.73552208514e-05" ixz="-0.0027086064463" iyy="0.0368974895998" iyz="0.000927856168734" izz="0.00288921192138"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19175" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.3835 0.0573716 0.065962"/></geometry>
    </collision>
  </link>
  <joint name="FL_thigh_rotor_fixed" type="fixed">
    <parent link="FL_hip"/>
    <child link="FL_thigh_rotor"/>
    <origin xyz="0 0.0457132 0" rpy="0 0 0"/>
  </joint>
  <link name="FL_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.527022230384"/>
      <inertia ixx="0.000708015593972" ixy="0" ixz="0" iyy="0.00117817423595" iyz="0" izz="0.000708015593972"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <origin xyz="0 0 -0.3835" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="300" velocity="12.8295439074"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.004266054 9.6642e-05 -0.218622612" rpy="0 0 0"/>
      <mass value="0.747216449928"/>
      <inertia ixx="0.0180867014099" ixy="3.3127709191e-07" ixz="4.89015953366e-05" iyy="0.0181901957711" iyz="-4.3830507545e-06" izz="0.000319240690904"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19175" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.3835 0.0319072 0.024544"/></geometry>
    </collision>
  </link>
  <joint name="FL_calf_rotor_fixed" type="fixed">
    <parent link="FL_thigh"/>
    <child link="FL_calf_rotor"/>
    <origin xyz="0 -0.1529398 0" rpy="0 0 0"/>
  </joint>
  <link name="FL_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.476485852128"/>
      <inertia ixx="0.00123560409283" ixy="0" ixz="0" iyy="0.00113000314907" iyz="0" izz="0.00123560409283"/>
    </inertial>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
    <origin xyz="0 0 -0.3835" rpy="0 0 0"/>
  </joint>
  <link name="FL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.21658447824"/>
      <inertia ixx="0.000143162669412" ixy="0" ixz="0" iyy="0.000143162669412" iyz="0" izz="0.000143162669412"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.040651"/></geometry>
    </collision>
  </link>

  <!-- ===================== FR leg ===================== -->
  <joint name="FR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <origin xyz="0.3692338 -0.078234 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.873" upper="1.047" effort="200" velocity="16.14794702"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.034040994 -0.023230896 -2.301e-05" rpy="0 0 0"/>
      <mass value="7.19421441887"/>
      <inertia ixx="0.0207832629609" ixy="0.00508000679018" ixz="1.65213831735e-05" iyy="0.0333475072944" iyz="-1.09066611798e-05" izz="0.0352355233954"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.127322 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.070564" length="0.0641212"/></geometry>
    </collision>
  </link>
  <joint name="FR_hip_rotor_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="FR_hip_rotor"/>
    <origin xyz="0.21473699 -0.078234 0" rpy="0 0 0"/>
  </joint>
  <link name="FR_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.527022230384"/>
      <inertia ixx="0.00117817423595" ixy="0" ixz="0" iyy="0.000708015593972" iyz="0" izz="0.000708015593972"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <origin xyz="0 -0.1331512 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="200" velocity="16.14794702"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.008601138 0.005947318 -0.073937266" rpy="0 0 0"/>
      <mass value="2.30662469326"/>
      <inertia ixx="0.0354539114476" ixy="-8.73552208514e-05" ixz="-0.0027086064463" iyy="0.0368974895998" iyz="-0.000927856168734" izz="0.00288921192138"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19175" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.3835 0.0573716 0.065962"/></geometry>
    </collision>
  </link>
  <joint name="FR_thigh_rotor_fixed" type="fixed">
    <parent link="FR_hip"/>
    <child link="FR_thigh_rotor"/>
    <origin xyz="0 -0.0457132 0" rpy="0 0 0"/>
  </joint>
  <link name="FR_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.527022230384"/>
      <inertia ixx="0.000708015593972" ixy="0" ixz="0" iyy="0.00117817423595" iyz="0" izz="0.000708015593972"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <origin xyz="0 0 -0.3835" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="300" velocity="12.8295439074"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.004266054 9.6642e-05 -0.218622612" rpy="0 0 0"/>
      <mass value="0.747216449928"/>
      <inertia ixx="0.0180867014099" ixy="3.3127709191e-07" ixz="4.89015953366e-05" iyy="0.0181901957711" iyz="-4.3830507545e-06" izz="0.000319240690904"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19175" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.3835 0.0319072 0.024544"/></geometry>
    </collision>
  </link>
  <joint name="FR_calf_rotor_fixed" type="fixed">
    <parent link="FR_thigh"/>
    <child link="FR_calf_rotor"/>
    <origin xyz="0 0.1529398 0" rpy="0 0 0"/>
  </joint>
  <link name="FR_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.476485852128"/>
      <inertia ixx="0.00123560409283" ixy="0" ixz="0" iyy="0.00113000314907" iyz="0" izz="0.00123560409283"/>
    </inertial>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
    <origin xyz="0 0 -0.3835" rpy="0 0 0"/>
  </joint>
  <link name="FR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.21658447824"/>
      <inertia ixx="0.000143162669412" ixy="0" ixz="0" iyy="0.000143162669412" iyz="0" izz="0.000143162669412"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.040651"/></geometry>
    </collision>
  </link>

  <!-- ===================== RL leg ===================== -->
  <joint name="RL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <origin xyz="-0.3692338 0.078234 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.873" upper="1.047" effort="200" velocity="16.14794702"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.034040994 0.023230896 -2.301e-05" rpy="0 0 0"/>
      <mass value="7.19421441887"/>
      <inertia ixx="0.0207832629609" ixy="0.00508000679018" ixz="-1.65213831735e-05" iyy="0.0333475072944" iyz="1.09066611798e-05" izz="0.0352355233954"/>
    </inertial>
    <collision>
      <origin xyz="0 0.127322 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.070564" length="0.0641212"/></geometry>
    </collision>
  </link>
  <joint name="RL_hip_rotor_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="RL_hip_rotor"/>
    <origin xyz="-0.21473699 0.078234 0" rpy="0 0 0"/>
  </joint>
  <link name="RL_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.527022230384"/>
      <inertia ixx="0.00117817423595" ixy="0" ixz="0" iyy="0.000708015593972" iyz="0" izz="0.000708015593972"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <origin xyz="0 0.1331512 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="200" velocity="16.14794702"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.008601138 -0.005947318 -0.073937266" rpy="0 0 0"/>
      <mass value="2.30662469326"/>
      <inertia ixx="0.0354539114476" ixy="8.73552208514e-05" ixz="-0.0027086064463" iyy="0.0368974895998" iyz="0.000927856168734" izz="0.00288921192138"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19175" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.3835 0.0573716 0.065962"/></geometry>
    </collision>
  </link>
  <joint name="RL_thigh_rotor_fixed" type="fixed">
    <parent link="RL_hip"/>
    <child link="RL_thigh_rotor"/>
    <origin xyz="0 0.0457132 0" rpy="0 0 0"/>
  </joint>
  <link name="RL_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.527022230384"/>
      <inertia ixx="0.000708015593972" ixy="0" ixz="0" iyy="0.00117817423595" iyz="0" izz="0.000708015593972"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <origin xyz="0 0 -0.3835" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="300" velocity="12.8295439074"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.004266054 9.6642e-05 -0.218622612" rpy="0 0 0"/>
      <mass value="0.747216449928"/>
      <inertia ixx="0.0180867014099" ixy="3.3127709191e-07" ixz="4.89015953366e-05" iyy="0.0181901957711" iyz="-4.3830507545e-06" izz="0.000319240690904"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19175" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.3835 0.0319072 0.024544"/></geometry>
    </collision>
  </link>
  <joint name="RL_calf_rotor_fixed" type="fixed">
    <parent link="RL_thigh"/>
    <child link="RL_calf_rotor"/>
    <origin xyz="0 -0.1529398 0" rpy="0 0 0"/>
  </joint>
  <link name="RL_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.476485852128"/>
      <inertia ixx="0.00123560409283" ixy="0" ixz="0" iyy="0.00113000314907" iyz="0" izz="0.00123560409283"/>
    </inertial>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
    <origin xyz="0 0 -0.3835" rpy="0 0 0"/>
  </joint>
  <link name="RL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.21658447824"/>
      <inertia ixx="0.000143162669412" ixy="0" ixz="0" iyy="0.000143162669412" iyz="0" izz="0.000143162669412"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.040651"/></geometry>
    </collision>
  </link>

  <!-- ===================== RR leg ===================== -->
  <joint name="RR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <origin xyz="-0.3692338 -0.078234 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.873" upper="1.047" effort="200" velocity="16.14794702"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.034040994 -0.023230896 -2.301e-05" rpy="0 0 0"/>
      <mass value="7.19421441887"/>
      <inertia ixx="0.0207832629609" ixy="-0.00508000679018" ixz="-1.65213831735e-05" iyy="0.0333475072944" iyz="-1.09066611798e-05" izz="0.0352355233954"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.127322 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.070564" length="0.0641212"/></geometry>
    </collision>
  </link>
  <joint name="RR_hip_rotor_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="RR_hip_rotor"/>
    <origin xyz="-0.21473699 -0.078234 0" rpy="0 0 0"/>
  </joint>
  <link name="RR_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.527022230384"/>
      <inertia ixx="0.00117817423595" ixy="0" ixz="0" iyy="0.000708015593972" iyz="0" izz="0.000708015593972"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <origin xyz="0 -0.1331512 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="3.927" effort="200" velocity="16.14794702"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.008601138 0.005947318 -0.073937266" rpy="0 0 0"/>
      <mass value="2.30662469326"/>
      <inertia ixx="0.0354539114476" ixy="-8.73552208514e-05" ixz="-0.0027086064463" iyy="0.0368974895998" iyz="-0.000927856168734" izz="0.00288921192138"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19175" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.3835 0.0573716 0.065962"/></geometry>
    </collision>
  </link>
  <joint name="RR_thigh_rotor_fixed" type="fixed">
    <parent link="RR_hip"/>
    <child link="RR_thigh_rotor"/>
    <origin xyz="0 -0.0457132 0" rpy="0 0 0"/>
  </joint>
  <link name="RR_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.527022230384"/>
      <inertia ixx="0.000708015593972" ixy="0" ixz="0" iyy="0.00117817423595" iyz="0" izz="0.000708015593972"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <origin xyz="0 0 -0.3835" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.775" upper="-0.611" effort="300" velocity="12.8295439074"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.004266054 9.6642e-05 -0.218622612" rpy="0 0 0"/>
      <mass value="0.747216449928"/>
      <inertia ixx="0.0180867014099" ixy="3.3127709191e-07" ixz="4.89015953366e-05" iyy="0.0181901957711" iyz="-4.3830507545e-06" izz="0.000319240690904"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.19175" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.3835 0.0319072 0.024544"/></geometry>
    </collision>
  </link>
  <joint name="RR_calf_rotor_fixed" type="fixed">
    <parent link="RR_thigh"/>
    <child link="RR_calf_rotor"/>
    <origin xyz="0 0.1529398 0" rpy="0 0 0"/>
  </joint>
  <link name="RR_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.476485852128"/>
      <inertia ixx="0.00123560409283" ixy="0" ixz="0" iyy="0.00113000314907" iyz="0" izz="0.00123560409283"/>
    </inertial>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
    <origin xyz="0 0 -0.3835" rpy="0 0 0"/>
  </joint>
  <link name="RR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.21658447824"/>
      <inertia ixx="0.000143162669412" ixy="0" ixz="0" iyy="0.000143162669412" iyz="0" izz="0.000143162669412"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.040651"/></geometry>
    </collision>
  </link>
</robot>
