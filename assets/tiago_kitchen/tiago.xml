<!--
  PAL TIAGo (steel, one arm, parallel gripper) built from primitive geoms.

  Kinematics, joint ranges, damping, masses and inertials are those of the MuJoCo Menagerie
  model pal_tiago/tiago.xml @ dd150f1b (MuJoCo Menagerie); the free
  joint is replaced by a planar base (slides base_x, base_y and hinge base_yaw), the wheels and
  casters are fixed geoms on base_link (their masses folded into its inertial), and the meshes
  by boxes / capsules sized from the PAL meshes (PAL tiago_description).

  Body order is chosen so that qpos[0:15] is exactly the planning configuration of
  docs/DESIGN.md: base_x base_y base_yaw torso arm_1..arm_7 left_finger right_finger head_1
  head_2.

  Collision bit groups (contype = own bit, conaffinity = groups it touches):
    1 arm (arm_1 .. fingers)   2 robot body (base, torso, head)   4 static kitchen
    8 movable objects          16 attached-object ghosts (planning copy only)   32 floor
  The robot body never touches the floor (the base is kinematically planar) nor itself.
  All robot bodies use gravcomp="1" (the real arm controller compensates gravity), so the
  position actuators track without a gravity sag.
-->
<mujoco model="tiago">
  <default>
    <default class="tiago">
      <joint axis="0 0 1"/>
      <geom contype="2" conaffinity="13" group="0" rgba="0.92 0.92 0.92 1"/>
      <position dampratio="1" inheritrange="1"/>
      <default class="tiago_arm">
        <geom contype="1" conaffinity="47"/>
        <joint frictionloss="1"/>
        <default class="tiago_finger">
          <geom condim="4" friction="1.5 0.02 0.001" solref="0.01 1" rgba="0.1 0.1 0.1 1"/>
        </default>
      </default>
      <default class="tiago_visual">
        <geom contype="0" conaffinity="0" group="2" mass="0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base_link" childclass="tiago" gravcomp="1">
      <joint name="base_x" type="slide" axis="1 0 0" range="-3 3" damping="100"/>
      <joint name="base_y" type="slide" axis="0 1 0" range="-3 3" damping="100"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" damping="50"/>
      <!-- Menagerie base 47.112 kg + two wheels 4.4 kg + four casters 0.14 kg (fixed here) -->
      <inertial pos="-0.01 -0.002 0.127" mass="56.472" diaginertia="2.47 2.29 1.29"/>
      <geom name="base_shell" type="cylinder" size="0.26 0.1375" pos="0 0 0.1625"
            rgba="0.95 0.95 0.95 1"/>
      <geom name="base_ring" class="tiago_visual" type="cylinder" size="0.262 0.012"
            pos="0 0 0.13" rgba="1 0.487 0 1"/>
      <geom name="wheel_right" type="cylinder" size="0.0985 0.022" pos="0 -0.2022 0.0985"
            quat="0.707107 -0.707107 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom name="wheel_left" type="cylinder" size="0.0985 0.022" pos="0 0.2022 0.0985"
            quat="0.707107 -0.707107 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom name="caster_front_right" type="sphere" size="0.025" pos="0.1535 -0.102 0.025"
            rgba="0.1 0.1 0.1 1"/>
      <geom name="caster_front_left" type="sphere" size="0.025" pos="0.1535 0.102 0.025"
            rgba="0.1 0.1 0.1 1"/>
      <geom name="caster_back_right" type="sphere" size="0.025" pos="-0.1895 -0.102 0.025"
            rgba="0.1 0.1 0.1 1"/>
      <geom name="caster_back_left" type="sphere" size="0.025" pos="-0.1895 0.102 0.025"
            rgba="0.1 0.1 0.1 1"/>
      <geom name="laser" class="tiago_visual" type="box" size="0.03 0.03 0.03"
            pos="0.23 0 0.31" rgba="0.1 0.1 0.1 1"/>
      <!-- torso_fix plate: full width at the back, narrower nose in front (the mesh bbox is
           y +-0.125; a full-width box would touch the fingers of the Kautham home pose) -->
      <geom name="torso_fix" type="box" size="0.1135 0.125 0.055" pos="-0.0625 0 0.344"
            rgba="0.9 0.9 0.9 1"/>
      <geom name="torso_fix_nose" type="box" size="0.085 0.105 0.055" pos="0.136 0 0.344"
            rgba="0.9 0.9 0.9 1"/>
      <geom name="torso_column" type="box" size="0.09 0.1 0.275" pos="-0.062 0 0.5685"
            rgba="0.1 0.1 0.1 1"/>
      <camera name="follow" mode="trackcom" pos="-1.9 -1.9 1.9"
              xyaxes="0.7071 -0.7071 0 0.2883 0.2883 0.9131"/>

      <body name="torso_lift_link" pos="-0.062 0 0.8885" gravcomp="1">
        <inertial pos="0.031711 -0.001004 -0.187315" mass="6.281737"
                  diaginertia="0.230972 0.235034 0.080705"/>
        <joint name="torso_lift_joint" type="slide" range="0 0.35" damping="2000"
               actuatorfrcrange="-500 500"/>
        <geom name="torso_shoulder" type="box" size="0.2005 0.165 0.0785"
              pos="0.0365 0 -0.0755"/>
        <geom name="torso_sleeve" type="box" size="0.115 0.115 0.1565" pos="0 0 -0.3105"/>

        <body name="arm_1_link" pos="0.15505 0.014 -0.151" quat="0.707107 0 0 -0.707107"
              childclass="tiago_arm">
          <inertial pos="0.061191 -0.022397 -0.012835" mass="1.56343"
                    diaginertia="0.00510233 0.00510233 0.00510233"/>
          <joint name="arm_1_joint" range="0 2.74889" damping="10" actuatorfrcrange="-43 43"/>
          <geom name="arm_1" type="capsule" size="0.065" fromto="0 0 0 0.125 0.0195 -0.031"/>
          <body name="arm_2_link" pos="0.125 0.0195 -0.031" quat="0.707107 0.707107 0 0" gravcomp="1">
            <inertial pos="0.030432 0.000229 -0.005942" mass="1.8004"
                      diaginertia="0.00437229 0.00432701 0.0017837"/>
            <joint name="arm_2_joint" range="-1.5708 1.09083" damping="10"
                   actuatorfrcrange="-43 43"/>
            <geom name="arm_2" type="capsule" size="0.055" fromto="0 0 0 0.0895 0 -0.0015"
                  rgba="0.15 0.15 0.15 1"/>
            <body name="arm_3_link" pos="0.0895 0 -0.0015" quat="0.5 -0.5 -0.5 0.5" gravcomp="1">
              <inertial pos="0.007418 -0.004361 -0.134194" mass="1.8"
                        diaginertia="0.0200771 0.0196154 0.00264853"/>
              <joint name="arm_3_joint" range="-3.53429 1.5708" damping="10"
                     actuatorfrcrange="-26 26"/>
              <geom name="arm_3" type="capsule" size="0.055" fromto="0 0 0 -0.02 -0.027 -0.222"
                    rgba="0.15 0.15 0.15 1"/>
              <body name="arm_4_link" pos="-0.02 -0.027 -0.222" quat="0.5 -0.5 -0.5 -0.5" gravcomp="1">
                <inertial pos="-0.095658 0.014666 0.018133" mass="1.4327"
                          diaginertia="0.002040 0.008424 0.008686"/>
                <joint name="arm_4_joint" range="-0.392699 2.35619" damping="10"
                       actuatorfrcrange="-26 26"/>
                <geom name="arm_4" type="capsule" size="0.055" fromto="0 0 0 -0.162 0.02 0.027"
                      rgba="0.15 0.15 0.15 1"/>
                <body name="arm_5_link" pos="-0.162 0.02 0.027" quat="0.707107 0 -0.707107 0" gravcomp="1">
                  <inertial pos="0.001078 -0.000151 -0.077173" mass="0.935914"
                            diaginertia="0.00103619 0.000794527 0.000439824"/>
                  <joint name="arm_5_joint" range="-2.0944 2.0944" damping="1"
                         actuatorfrcrange="-3 3"/>
                  <geom name="arm_5" type="capsule" size="0.05" fromto="0 0 0.01 0 0 0.1"
                        rgba="0.85 0.85 0.85 1"/>
                  <body name="arm_6_link" pos="0 0 0.15" quat="0.5 -0.5 -0.5 -0.5" gravcomp="1">
                    <inertial pos="-0.000153 -0.003122 0.000183" mass="0.302758"
                              diaginertia="3.85419e-05 3.33205e-05 3.29226e-05"/>
                    <joint name="arm_6_joint" range="-1.41372 1.41372" damping="1"
                           actuatorfrcrange="-6.6 6.6"/>
                    <geom name="arm_6" type="sphere" size="0.045" rgba="0.85 0.85 0.85 1"/>
                    <body name="arm_7_link" quat="0.5 0.5 0.5 0.5" gravcomp="1">
                      <inertial pos="-0.000173894 0.000176395 0.0817355" mass="1.00276"
                                diaginertia="0.0025841 0.0022568 0.000746434"/>
                      <joint name="arm_7_joint" range="-2.0944 2.0944" damping="1"
                             actuatorfrcrange="-6.6 6.6"/>
                      <geom name="wrist_flange" class="tiago_visual" type="cylinder"
                            size="0.025 0.0135" pos="0 0 0.058" rgba="0.2 0.2 0.2 1"/>
                      <geom name="palm" type="box" size="0.039 0.0516 0.0582"
                            pos="0 0 0.1165"/>
                      <site name="gripper_tcp" pos="0 0 0.2399" size="0.006"
                            rgba="1 0 0 0.6" group="3"/>
                      <body name="gripper_left_finger_link" pos="0 0 0.076575"
                            quat="0 -0.707107 0.707107 0">
                        <inertial pos="-0.008658 -0.019724 -0.149125" mass="0.107001"
                                  diaginertia="0.000242 0.000236 0.000018"/>
                        <joint name="gripper_left_finger_joint" type="slide" axis="-1 0 0"
                               range="0 0.045" damping="80" frictionloss="1.0"/>
                        <geom name="gripper_left_finger_pad" class="tiago_finger" type="box"
                              size="0.0041 0.0275 0.0604" pos="-0.0041 -0.0025 -0.1584"/>
                      </body>
                      <body name="gripper_right_finger_link" pos="0 0 0.076575"
                            quat="0 -0.707107 0.707107 0">
                        <inertial pos="0.008658 0.019724 -0.149125" mass="0.107001"
                                  diaginertia="0.000242 0.000236 0.000018"/>
                        <joint name="gripper_right_finger_joint" type="slide" axis="1 0 0"
                               range="0 0.045" damping="80" frictionloss="1.0"/>
                        <geom name="gripper_right_finger_pad" class="tiago_finger" type="box"
                              size="0.0041 0.0275 0.0604" pos="0.0041 0.0025 -0.1584"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>

        <body name="head_1_link" pos="0.182 0 0" gravcomp="1">
          <inertial pos="-0.00508 0.00237 0.07229" mass="0.6222"
                    diaginertia="0.00140223 0.00121968 0.000861083"/>
          <joint name="head_1_joint" range="-1.309 1.309" damping="0.5"
                 actuatorfrcrange="-5.197 5.197"/>
          <geom name="head_pan" type="box" size="0.08 0.043 0.0845" pos="0.01 0 0.0885"/>
          <body name="head_2_link" pos="0.005 0 0.098" quat="0.707107 0.707107 0 0" gravcomp="1">
            <inertial pos="0.0558274 0.0609987 1.58542e-05" mass="0.88693"
                      diaginertia="0.00554181 0.00436261 0.00347586"/>
            <joint name="head_2_joint" range="-1.0472 0.785398" damping="0.5"
                   actuatorfrcrange="-5.197 5.197"/>
            <geom name="head" type="box" size="0.0935 0.0865 0.13" pos="0.0145 0.0385 0"/>
            <geom name="head_eyes" class="tiago_visual" type="box" size="0.01 0.02 0.08"
                  pos="0.105 0.08 0" rgba="0.1 0.1 0.1 1"/>
            <camera name="head_camera" pos="0.0908 0.08 0" euler="0 -1.57 0" fovy="45.5"
                    resolution="640 480"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="arm_1_link" body2="base_link"/>
    <exclude body1="arm_1_link" body2="arm_3_link"/>
    <exclude body1="arm_2_link" body2="torso_lift_link"/>
    <exclude body1="arm_3_link" body2="torso_lift_link"/>
    <exclude body1="gripper_left_finger_link" body2="gripper_right_finger_link"/>
    <!-- They never touch: over the whole ranges of arm_1, head_1 and head_2 (the only joints
         between them) they come no closer than about 6.7 cm, at least 3 cm by the proof in
         tests/test_world.py (a grid and a Lipschitz bound); yet they are inside each other's
         bounding spheres in every arm configuration, so left in, the pair cost every
         collision check a capsule-box test for nothing. -->
    <exclude body1="arm_1_link" body2="head_1_link"/>
    <exclude body1="arm_1_link" body2="head_2_link"/>
    <!-- Likewise, by the same proof over the joints between each pair (the torso slide,
         arm_1 and arm_2; arm_4 and arm_5; arm_6 and arm_7): closest on the grid 3.0, 4.1
         and 1.6 cm, at least 0.8, 2.1 and 0.6 cm over the whole ranges. They pass the
         bounding-sphere test in a quarter to a half of random arm states. -->
    <exclude body1="base_link" body2="arm_2_link"/>
    <exclude body1="arm_3_link" body2="arm_5_link"/>
    <exclude body1="arm_5_link" body2="arm_7_link"/>
  </contact>

  <!-- One position actuator per planning joint, in configuration order. The base gains are
       stiff so the planar base tracks its path like Kautham's kinematic base. -->
  <actuator>
    <position name="base_x_pos" class="tiago" joint="base_x" kp="100000"/>
    <position name="base_y_pos" class="tiago" joint="base_y" kp="100000"/>
    <position name="base_yaw_pos" class="tiago" joint="base_yaw" kp="20000" inheritrange="0"/>
    <position name="torso_lift_joint_pos" class="tiago" joint="torso_lift_joint" kp="30000"/>
    <position name="arm_1_joint_pos" class="tiago" joint="arm_1_joint" kp="3000"/>
    <position name="arm_2_joint_pos" class="tiago" joint="arm_2_joint" kp="3000"/>
    <position name="arm_3_joint_pos" class="tiago" joint="arm_3_joint" kp="3000"/>
    <position name="arm_4_joint_pos" class="tiago" joint="arm_4_joint" kp="3000"/>
    <position name="arm_5_joint_pos" class="tiago" joint="arm_5_joint" kp="500"/>
    <position name="arm_6_joint_pos" class="tiago" joint="arm_6_joint" kp="500"/>
    <position name="arm_7_joint_pos" class="tiago" joint="arm_7_joint" kp="500"/>
    <position name="gripper_left_finger_joint_pos" class="tiago"
              joint="gripper_left_finger_joint" kp="1000" forcerange="-20 20"/>
    <position name="gripper_right_finger_joint_pos" class="tiago"
              joint="gripper_right_finger_joint" kp="1000" forcerange="-20 20"/>
    <position name="head_1_joint_pos" class="tiago" joint="head_1_joint" kp="20"/>
    <position name="head_2_joint_pos" class="tiago" joint="head_2_joint" kp="20"/>
  </actuator>
</mujoco>
