<?xml version="1.0"?>
<!--
  KUKA youBot (omni-base + 5-DoF arm + parallel gripper) plus a wrist RGB-D camera, for youbot-orbit.

  Plain URDF (no xacro), kinematics only: no inertials, no meshes. Read at start-up by
  orbit::fw::load_robot_model (firmware/src/robot_description.cpp), which checks the arm chain
  base_link -> arm_link_0 -> arm_joint_1..5 -> arm_link_5 -> gripper_palm_link / wrist_camera.

  Source keys (see /work/shared/reference/youbot-facts.md):
    MD  = mas-group/youbot_description @65489aa (facts sheet section 1 and 2)
    DS  = KUKA youBot data sheet ("omni-directional mobile platform: length 580 mm, width 380 mm,
          height 140 mm"); not in the facts sheet, quoted from the published youBot specification.
  "chosen: why" marks a value picked here, with the reason.
  All lengths in m, angles in rad (degrees in the comments), velocities in rad/s or m/s, efforts in N m or N.
-->
<robot name="youbot">

  <!-- ==================================================================== base -->

  <!-- Root: the point on the floor below base_link. -->
  <link name="base_footprint"/>

  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <!-- z 0.0815 derived: wheel axis at z -0.034 in base_link (MD base.urdf.xacro L16-18) plus the
         wheel radius 0.0475 (MD base.urdf.xacro L26) = 0.0815 above the floor. The loader recomputes
         it from the wheel joints and wheel collision radius and refuses a mismatch. -->
    <origin xyz="0 0 0.0815" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <collision>
      <!-- Footprint box centred on base_link (chosen: BaseFootprint is a rectangle centred on
           base_link; the loader requires a zero x/y offset and no rotation). z 0: chosen, the
           controller uses only length and width. -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <!-- 0.580 x 0.380 x 0.14: DS (length, width, height of the omni-base). -->
        <box size="0.580 0.380 0.14"/>
      </geometry>
    </collision>
  </link>

  <!-- Wheels. Positions (+-0.228, +-0.158, -0.034): MD base.urdf.xacro L16-18 (facts sheet section 2).
       Axis 0 1 0: chosen, the wheel spins about the base's lateral axis (as in MD). The loader only
       reads their origins and collision radius (for base_link_height); the mecanum kinematics use
       the youbot_driver parameters from the firmware config, not these positions. -->
  <joint name="wheel_joint_fl" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_link_fl"/>
    <origin xyz="0.228 0.158 -0.034" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- effort 30, velocity 16.21: velocity is AP4 at the wheel (facts sheet section 2, YA base*.cfg);
         effort chosen: an upper bound, not used by the controller. -->
    <limit effort="30" velocity="16.21"/>
  </joint>
  <link name="wheel_link_fl">
    <collision>
      <!-- rpy 1.5707963267948966 0 0: chosen, turns the URDF cylinder's z axis onto the wheel axis y. -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry>
        <!-- radius 0.0475: MD base.urdf.xacro L26; length 0.05: chosen (approximate wheel width). -->
        <cylinder radius="0.0475" length="0.05"/>
      </geometry>
    </collision>
  </link>

  <joint name="wheel_joint_fr" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_link_fr"/>
    <origin xyz="0.228 -0.158 -0.034" rpy="0 0 0"/>  <!-- MD base.urdf.xacro L16-18 -->
    <axis xyz="0 1 0"/>                                <!-- chosen, as wheel_joint_fl -->
    <limit effort="30" velocity="16.21"/>              <!-- as wheel_joint_fl -->
  </joint>
  <link name="wheel_link_fr">
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>  <!-- as wheel_link_fl -->
      <geometry>
        <cylinder radius="0.0475" length="0.05"/>         <!-- as wheel_link_fl -->
      </geometry>
    </collision>
  </link>

  <joint name="wheel_joint_bl" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_link_bl"/>
    <origin xyz="-0.228 0.158 -0.034" rpy="0 0 0"/>  <!-- MD base.urdf.xacro L16-18 -->
    <axis xyz="0 1 0"/>                                <!-- chosen, as wheel_joint_fl -->
    <limit effort="30" velocity="16.21"/>              <!-- as wheel_joint_fl -->
  </joint>
  <link name="wheel_link_bl">
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>  <!-- as wheel_link_fl -->
      <geometry>
        <cylinder radius="0.0475" length="0.05"/>         <!-- as wheel_link_fl -->
      </geometry>
    </collision>
  </link>

  <joint name="wheel_joint_br" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_link_br"/>
    <origin xyz="-0.228 -0.158 -0.034" rpy="0 0 0"/>  <!-- MD base.urdf.xacro L16-18 -->
    <axis xyz="0 1 0"/>                                 <!-- chosen, as wheel_joint_fl -->
    <limit effort="30" velocity="16.21"/>               <!-- as wheel_joint_fl -->
  </joint>
  <link name="wheel_link_br">
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>  <!-- as wheel_link_fl -->
      <geometry>
        <cylinder radius="0.0475" length="0.05"/>         <!-- as wheel_link_fl -->
      </geometry>
    </collision>
  </link>

  <!-- Front Hokuyo laser. xyz 0.3 0 -0.03: MD robots/youbot.urdf.xacro L47, L60.
       rpy 0 0 0: chosen (MD mounts it unrotated; scan plane = base x-y plane). -->
  <joint name="base_laser_front_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_laser_front_link"/>
    <origin xyz="0.3 0 -0.03" rpy="0 0 0"/>
  </joint>
  <link name="base_laser_front_link"/>

  <!-- ===================================================================== arm -->
  <!-- Origins, rpy, axes: MD urdf/youbot_arm/arm.urdf.xacro L50/93/137/172/208 (facts sheet section 1).
       Limits, velocities: MD urdf/youbot_arm/limits.urdf.xacro L9-13 (facts sheet section 1).
       Velocity pi/2 = 1.5707963267948966. Efforts: facts sheet section 1 table, column "effort". -->

  <joint name="arm_joint_0" type="fixed">
    <parent link="base_link"/>
    <child link="arm_link_0"/>
    <!-- 0.143 0 0.046: MD robots/youbot.urdf.xacro L51 (facts sheet section 1, row J0). -->
    <origin xyz="0.143 0 0.046" rpy="0 0 0"/>
  </joint>
  <link name="arm_link_0"/>

  <joint name="arm_joint_1" type="revolute">
    <parent link="arm_link_0"/>
    <child link="arm_link_1"/>
    <!-- xyz 0.024 0 0.096, yaw 170 deg = 2.9670597283903604: MD arm.urdf.xacro L50 -->
    <origin xyz="0.024 0 0.096" rpy="0 0 2.9670597283903604"/>
    <axis xyz="0 0 -1"/>  <!-- MD arm.urdf.xacro L50 -->
    <!-- [0, 5.8992], pi/2: MD limits.urdf.xacro L9; effort 9.5: facts sheet section 1 -->
    <limit lower="0" upper="5.8992" velocity="1.5707963267948966" effort="9.5"/>
  </joint>
  <link name="arm_link_1"/>

  <joint name="arm_joint_2" type="revolute">
    <parent link="arm_link_1"/>
    <child link="arm_link_2"/>
    <!-- xyz 0.033 0 0.019, pitch -65 deg = -1.1344640137963142: MD arm.urdf.xacro L93 -->
    <origin xyz="0.033 0 0.019" rpy="0 -1.1344640137963142 0"/>
    <axis xyz="0 1 0"/>  <!-- MD arm.urdf.xacro L93 -->
    <!-- [0, 2.7053], pi/2: MD limits.urdf.xacro L10; effort 9.5: facts sheet section 1 -->
    <limit lower="0" upper="2.7053" velocity="1.5707963267948966" effort="9.5"/>
  </joint>
  <link name="arm_link_2"/>

  <joint name="arm_joint_3" type="revolute">
    <parent link="arm_link_2"/>
    <child link="arm_link_3"/>
    <!-- xyz 0 0 0.155, pitch 146 deg = 2.548180707911721: MD arm.urdf.xacro L137 -->
    <origin xyz="0 0 0.155" rpy="0 2.548180707911721 0"/>
    <axis xyz="0 1 0"/>  <!-- MD arm.urdf.xacro L137 -->
    <!-- [-5.1836, 0], pi/2: MD limits.urdf.xacro L11; effort 6: facts sheet section 1 -->
    <limit lower="-5.1836" upper="0" velocity="1.5707963267948966" effort="6"/>
  </joint>
  <link name="arm_link_3"/>

  <joint name="arm_joint_4" type="revolute">
    <parent link="arm_link_3"/>
    <child link="arm_link_4"/>
    <!-- xyz 0 0 0.135, pitch -102.5 deg = -1.7889624832941877: MD arm.urdf.xacro L172 -->
    <origin xyz="0 0 0.135" rpy="0 -1.7889624832941877 0"/>
    <axis xyz="0 1 0"/>  <!-- MD arm.urdf.xacro L172 -->
    <!-- [0, 3.5779], pi/2: MD limits.urdf.xacro L12; effort 2: facts sheet section 1 -->
    <limit lower="0" upper="3.5779" velocity="1.5707963267948966" effort="2"/>
  </joint>
  <link name="arm_link_4"/>

  <joint name="arm_joint_5" type="revolute">
    <parent link="arm_link_4"/>
    <child link="arm_link_5"/>
    <!-- xyz -0.002 0 0.130, yaw 167.5 deg = 2.923426497090502: MD arm.urdf.xacro L208 -->
    <origin xyz="-0.002 0 0.130" rpy="0 0 2.923426497090502"/>
    <axis xyz="0 0 -1"/>  <!-- MD arm.urdf.xacro L208 -->
    <!-- [0, 5.8469], pi/2: MD limits.urdf.xacro L13; effort 1: facts sheet section 1 -->
    <limit lower="0" upper="5.8469" velocity="1.5707963267948966" effort="1"/>
  </joint>
  <!-- arm_link_5's z axis is the gripper approach direction; the fingers sit at z 0.046. -->
  <link name="arm_link_5"/>

  <!-- ================================================================= gripper -->

  <joint name="gripper_palm_joint" type="fixed">
    <parent link="arm_link_5"/>
    <child link="gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- zero offset on arm_link_5: facts sheet section 1 "Gripper palm" -->
  </joint>
  <link name="gripper_palm_link"/>

  <joint name="gripper_finger_joint_l" type="prismatic">
    <parent link="gripper_palm_link"/>
    <child link="gripper_finger_link_l"/>
    <origin xyz="0.004 0.008 0.046" rpy="0 0 0"/>  <!-- MD gripper.urdf.xacro L46-87 (facts sheet section 1) -->
    <axis xyz="0 -1 0"/>                            <!-- MD gripper.urdf.xacro L46-87 (facts sheet section 1) -->
    <!-- [0, 0.0115] m, 0.1 m/s: MD gripper.urdf.xacro L46-87; effort 1 N: chosen, a placeholder
         (the facts sheet gives none; the controller does not use it). -->
    <limit lower="0" upper="0.0115" velocity="0.1" effort="1"/>
  </joint>
  <link name="gripper_finger_link_l"/>

  <joint name="gripper_finger_joint_r" type="prismatic">
    <parent link="gripper_palm_link"/>
    <child link="gripper_finger_link_r"/>
    <origin xyz="0.004 -0.008 0.046" rpy="0 0 0"/>  <!-- MD gripper.urdf.xacro L46-87 (facts sheet section 1) -->
    <!-- 0 1 0: chosen, the mirror of the left finger so that both fingers move symmetrically for
         the same joint value (the facts sheet states one axis, (0, -1, 0), for "the fingers"). -->
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0115" velocity="0.1" effort="1"/>  <!-- as gripper_finger_joint_l -->
  </joint>
  <link name="gripper_finger_link_r"/>

  <!-- ============================================================ wrist camera -->
  <!-- Not in youbot_description (facts sheet section 1 "Wrist camera: none"): this mount is chosen.
       Frame convention (used by the orbit/pan controllers, DESIGN section 4):
         x = optical axis (looks where the gripper points: arm_link_5's +z),
         y = image left (camera y points to the left of the image, i.e. image "right/left" axis),
         z = image up.
       With the arm stretched forward and the gripper looking forward along base x
       (q = 170 deg, 155 deg, -146 deg, 102.5 deg, 167.5 deg), arm_link_5 has x = down, y = left,
       z = forward in base_link, so rpy 0 -pi/2 0 (a -90 deg pitch: camera x = link5 z,
       camera y = link5 y, camera z = -link5 x) gives camera x = forward, y = left, z = up there.
       (This is the REP-103 body convention, not the z-forward "optical" convention.) -->
  <joint name="wrist_camera_joint" type="fixed">
    <parent link="arm_link_5"/>
    <child link="wrist_camera"/>
    <!-- xyz -0.045 0 0.05: chosen. 0.05 ahead of the palm along the approach axis; 0.045 along
         link5 -x (above the gripper in the pose above), outside the finger plane (the fingers move
         along link5 y at x 0.004), so the camera does not sit between the fingers.
         rpy 0 -1.5707963267948966 0: chosen, see the frame convention above. -->
    <origin xyz="-0.045 0 0.05" rpy="0 -1.5707963267948966 0"/>
  </joint>
  <link name="wrist_camera"/>

</robot>
