<?xml version="1.0" encoding="utf-8"?>
<!--
  cojump robot description: Unitree Go2 (jumper in the paper's hardware run).
  Written by hand for cojump from the numbers in shared/robots/reference/PARAMETERS.md, section 2,
  column RLG-GO2 (unitreerobotics/unitree_rl_gym resources/robots/go2/urdf/go2.urdf @25877c7),
  the file unitree_rl_gym's GO2RoughCfg uses. Our own clean file, not a copy; the reference URDF
  was only read for the inertia off-diagonals, mirroring signs and collision placements.

  Choices:
  - Masses, COMs, full inertias, position and velocity limits: RLG-GO2.
      hip   +-1.0472 rad, 30.1 rad/s, 23.7 N m
      thigh front -1.5708 .. 3.4907, rear -0.5236 .. 4.5379 rad, 30.1 rad/s, 23.7 N m
      calf  -2.7227 .. -0.83776 rad, 20.07 rad/s, 45.43 N m
  - Calf effort 45.43 N m instead of RLG-GO2's 35.55: value of ROS-GO2 (unitree_ros
    go2_description.urdf @a3b70ca) and of the MJCF ctrlrange (UMJ-GO2 / MJ-GO2), because the
    Co-jump paper (l.460) reports a Go2 calf peak torque above 40 N m.
  Total mass 15.017 kg (PARAMETERS.md 15.019 includes RLG's two 0.001 kg head links,
  whose collision shapes are put directly on the trunk here).

  Geometry: hip joint (+-0.1934, +-0.0465, 0); thigh joint (0, +-0.0955, 0) from hip;
  thigh = calf = 0.213 m; foot frame at (0, 0, -0.213) in the calf frame.
  Mirroring (PARAMETERS.md values are FR): left legs mirror COM y and ixy, iyz of hip, thigh and
  calf (as RLG-GO2 does); rear hips additionally mirror COM x and ixy, ixz.

  Collision, primitives only (no meshes, no visuals):
  - trunk box 0.3762 x 0.0935 x 0.114, plus head cylinder r 0.05 L 0.09 at (0.285, 0, 0.01)
    and head sphere r 0.047 at (0.293, 0, -0.06), all on the trunk link;
  - hip cylinder r 0.046 L 0.04 along y at (0, +-0.08, 0), + on left legs;
  - thigh box 0.11 x 0.0245 x 0.034 at (0, 0, -0.1065), long axis along the link (RLG-GO2 length;
    ROS-GO2 uses 0.213);
  - calf: RLG-GO2 has no calf box, it uses three cylinders, kept here on the calf link: r 0.013
    L 0.12 at (0.01, 0, -0.06) pitch -0.2; r 0.011 L 0.065 at (0.02, 0, -0.148) pitch 0.05; and
    r 0.0155 L 0.03 whose RLG pose (a further (-0.01, 0, -0.04) pitch 0.48 in the previous one)
    composes to (0.00801333, 0, -0.18745) pitch 0.53 in the calf frame
    (RLG-GO2's FL calf has a slightly different first cylinder, r 0.012 at (0.008, 0, -0.06)
    pitch -0.21; the FR / RL / RR values above are used on all four legs);
  - foot sphere r 0.022 at (-0.002, 0, 0) in the foot frame.
  Left out on purpose: imu / radar frames (mass 0), head links, the calflower links (their
  collisions were moved onto the calf link), and the Isaac Gym dont_collapse attribute.
  Joint dynamics: every joint carries <dynamics damping="0.0" friction="0.0"/> as explicit
  zeros. The real damping / friction (and rotor armature) values are unknown; simulators that
  need them must set them elsewhere (e.g. the MJCF files use damping, armature 0.01, frictionloss 0.2).
-->
<robot name="go2">

  <link name="trunk">
    <inertial>
      <origin xyz="0.021112 0 -0.005366" rpy="0 0 0"/>
      <mass value="6.921"/>
      <inertia ixx="0.02448" ixy="0.00012166" ixz="0.0014849" iyy="0.098077" iyz="-3.12e-05" izz="0.107"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3762 0.0935 0.114"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.285 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.293 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.047"/></geometry>
    </collision>
  </link>

  <!-- ===================== FL leg ===================== -->
  <joint name="FL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <origin xyz="0.1934 0.0465 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0472" upper="1.0472" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.0054 0.00194 -0.000105" rpy="0 0 0"/>
      <mass value="0.678"/>
      <inertia ixx="0.00048" ixy="-3.01e-06" ixz="1.11e-06" iyy="0.000884" iyz="-1.42e-06" izz="0.000596"/>
    </inertial>
    <collision>
      <origin xyz="0 0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <origin xyz="0 0.0955 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="3.4907" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.00374 -0.0223 -0.0327" rpy="0 0 0"/>
      <mass value="1.152"/>
      <inertia ixx="0.00584" ixy="8.72e-05" ixz="-0.000289" iyy="0.0058" iyz="0.000808" izz="0.00103"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.11 0.0245 0.034"/></geometry>
    </collision>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7227" upper="-0.83776" effort="45.43" velocity="20.07"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.00548 -0.000975 -0.115" rpy="0 0 0"/>
      <mass value="0.154"/>
      <inertia ixx="0.00108" ixy="3.4e-07" ixz="1.72e-05" iyy="0.0011" iyz="8.28e-06" izz="3.29e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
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
      <mass value="0.04"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
  </link>

  <!-- ===================== FR leg ===================== -->
  <joint name="FR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <origin xyz="0.1934 -0.0465 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0472" upper="1.0472" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.0054 -0.00194 -0.000105" rpy="0 0 0"/>
      <mass value="0.678"/>
      <inertia ixx="0.00048" ixy="3.01e-06" ixz="1.11e-06" iyy="0.000884" iyz="1.42e-06" izz="0.000596"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <origin xyz="0 -0.0955 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="3.4907" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.00374 0.0223 -0.0327" rpy="0 0 0"/>
      <mass value="1.152"/>
      <inertia ixx="0.00584" ixy="-8.72e-05" ixz="-0.000289" iyy="0.0058" iyz="-0.000808" izz="0.00103"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.11 0.0245 0.034"/></geometry>
    </collision>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7227" upper="-0.83776" effort="45.43" velocity="20.07"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.00548 0.000975 -0.115" rpy="0 0 0"/>
      <mass value="0.154"/>
      <inertia ixx="0.00108" ixy="-3.4e-07" ixz="1.72e-05" iyy="0.0011" iyz="-8.28e-06" izz="3.29e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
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
      <mass value="0.04"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
  </link>

  <!-- ===================== RL leg ===================== -->
  <joint name="RL_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <origin xyz="-0.1934 0.0465 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0472" upper="1.0472" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.0054 0.00194 -0.000105" rpy="0 0 0"/>
      <mass value="0.678"/>
      <inertia ixx="0.00048" ixy="3.01e-06" ixz="-1.11e-06" iyy="0.000884" iyz="-1.42e-06" izz="0.000596"/>
    </inertial>
    <collision>
      <origin xyz="0 0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <origin xyz="0 0.0955 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="4.5379" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.00374 -0.0223 -0.0327" rpy="0 0 0"/>
      <mass value="1.152"/>
      <inertia ixx="0.00584" ixy="8.72e-05" ixz="-0.000289" iyy="0.0058" iyz="0.000808" izz="0.00103"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.11 0.0245 0.034"/></geometry>
    </collision>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7227" upper="-0.83776" effort="45.43" velocity="20.07"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.00548 -0.000975 -0.115" rpy="0 0 0"/>
      <mass value="0.154"/>
      <inertia ixx="0.00108" ixy="3.4e-07" ixz="1.72e-05" iyy="0.0011" iyz="8.28e-06" izz="3.29e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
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
      <mass value="0.04"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
  </link>

  <!-- ===================== RR leg ===================== -->
  <joint name="RR_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <origin xyz="-0.1934 -0.0465 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0472" upper="1.0472" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.0054 -0.00194 -0.000105" rpy="0 0 0"/>
      <mass value="0.678"/>
      <inertia ixx="0.00048" ixy="-3.01e-06" ixz="-1.11e-06" iyy="0.000884" iyz="1.42e-06" izz="0.000596"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <origin xyz="0 -0.0955 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="4.5379" effort="23.7" velocity="30.1"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.00374 0.0223 -0.0327" rpy="0 0 0"/>
      <mass value="1.152"/>
      <inertia ixx="0.00584" ixy="-8.72e-05" ixz="-0.000289" iyy="0.0058" iyz="-0.000808" izz="0.00103"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.11 0.0245 0.034"/></geometry>
    </collision>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7227" upper="-0.83776" effort="45.43" velocity="20.07"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.00548 0.000975 -0.115" rpy="0 0 0"/>
      <mass value="0.154"/>
      <inertia ixx="0.00108" ixy="-3.4e-07" ixz="1.72e-05" iyy="0.0011" iyz="-8.28e-06" izz="3.29e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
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
      <mass value="0.04"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
  </link>
</robot>
