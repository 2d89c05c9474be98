<!-- Yaskawa Motoman SIA5F (7 DOF: S L E U R B T) with a sensorized parallel gripper.
     Kinematics, limits and speeds: docs/world.md (ROS-Industrial motoman_sia5d_support and the
     SIA5F datasheet). Angles in degrees (MuJoCo's default), lengths in metres. The robot base frame
     is the world frame of every restock scene; the floor lies below it. Loadable on its own. -->
<mujoco model="sia5f">
  <default>
    <default class="arm">
      <joint type="hinge" limited="true" damping="2" armature="0.5"/>
      <geom type="capsule" group="1" contype="1" conaffinity="1" rgba="0.16 0.33 0.68 1"
            friction="0.5 0.005 0.0001"/>
      <general biastype="affine"/>
    </default>
    <default class="wrist">
      <joint type="hinge" limited="true" damping="0.5" armature="0.1"/>
      <geom type="capsule" group="1" contype="1" conaffinity="1" rgba="0.16 0.33 0.68 1"/>
      <general biastype="affine"/>
    </default>
    <default class="gripper">
      <geom type="box" group="2" contype="1" conaffinity="1" rgba="0.25 0.25 0.27 1"/>
    </default>
    <!-- Soft sensorized pad: a 10 mm sphere whose crown is the pad face (its back 4 mm past the
         finger's outer side; an 8 mm one, flush, let products turn out of the grasp in the grasp
         benchmark), so it touches a product
         at one point as the soft-finger model has it (a box pad's corners would add lever torque),
         compliant, with torsional and rolling friction (condim 6). Sliding friction comes
         from the product (the pad's is lower, MuJoCo takes the maximum). The torsional friction
         given here is only the start: the backend sets it every physics step from the soft-contact
         law, 2 xi nu mu a with a = delta f_n^gamma (docs/world.md). solmix makes the pad's
         solref/solimp dominate the mixed contact parameters. -->
    <default class="pad">
      <geom type="sphere" group="2" contype="1" conaffinity="1" condim="6"
            friction="0.1 0.003 0.0001" solref="0.004 1" solimp="0.9 0.99 0.002 0.5 2"
            solmix="1000" rgba="0.9 0.55 0.1 1"/>
    </default>
  </default>

  <worldbody>
    <body name="base_link" pos="0 0 0">
      <geom class="arm" type="cylinder" size="0.09 0.1" pos="0 0 0.1" rgba="0.3 0.3 0.32 1"/>
      <inertial pos="0 0 0.1" mass="8" diaginertia="0.05 0.05 0.04"/>
      <body name="link_s" pos="0 0 0.31">
        <joint name="S" class="arm" axis="0 0 1" range="-180 180"/>
        <inertial pos="0 0 -0.05" mass="5" diaginertia="0.03 0.03 0.02"/>
        <geom class="arm" fromto="0 0 -0.1 0 0 0.04" size="0.075"/>
        <body name="link_l" pos="0 0 0">
          <joint name="L" class="arm" axis="0 1 0" range="-110 110"/>
          <inertial pos="0 0 0.13" mass="4.5" diaginertia="0.04 0.04 0.01"/>
          <geom class="arm" fromto="0 0 0 0 0 0.2" size="0.065"/>
          <body name="link_e" pos="0 0 0.27">
            <joint name="E" class="arm" axis="0 0 1" range="-170 170"/>
            <inertial pos="0.04 0 0" mass="3" diaginertia="0.01 0.01 0.01"/>
            <geom class="arm" fromto="0 0 -0.07 0 0 0.0" size="0.06"/>
            <geom class="arm" fromto="0 0 0 0.085 0 0" size="0.055"/>
            <body name="link_u" pos="0.085 0 0">
              <joint name="U" class="arm" axis="0 -1 0" range="-90 115"/>
              <inertial pos="0.13 0 0.03" mass="3" diaginertia="0.005 0.02 0.02"/>
              <geom class="arm" fromto="0 0 0 0.2 0 0.06" size="0.05"/>
              <body name="link_r" pos="0.27 0 0.06">
                <joint name="R" class="wrist" axis="-1 0 0" range="-180 180"/>
                <inertial pos="-0.02 0 0" mass="1.5" diaginertia="0.002 0.003 0.003"/>
                <geom class="wrist" fromto="-0.07 0 0 0 0 0" size="0.045"/>
                <body name="link_b" pos="0 0 0">
                  <joint name="B" class="wrist" axis="0 -1 0" range="-110 110"/>
                  <inertial pos="0.06 0 0" mass="1.2" diaginertia="0.001 0.002 0.002"/>
                  <geom class="wrist" fromto="0 0 0 0.1 0 0" size="0.04"/>
                  <body name="link_t" pos="0.134 0 0">
                    <joint name="T" class="wrist" axis="-1 0 0" range="-180 180"/>
                    <inertial pos="0 0 0" mass="0.3" diaginertia="0.0003 0.0003 0.0003"/>
                    <geom class="wrist" type="cylinder" fromto="-0.01 0 0 0.011 0 0" size="0.035"/>
                    <!-- tool0: the flange frame, z along the flange normal (URDF rpy -90 -90 -90) -->
                    <body name="tool0" pos="0.011 0 0" xyaxes="0 0 1 0 -1 0">
                      <site name="tool0" size="0.005" rgba="1 0 0 1"/>
                      <!-- Gripper: palm 60 mm along the approach axis (tool z); fingers slide along
                           tool y; a pad's inner face lies at y = +-q, so opening = qL + qR. -->
                      <body name="gripper" pos="0 0 0">
                        <inertial pos="0 0 0.03" mass="0.8" diaginertia="0.0008 0.0008 0.0005"/>
                        <geom class="gripper" size="0.025 0.05 0.03" pos="0 0 0.03"/>
                        <site name="tcp" pos="0 0 0.115" xyaxes="0 0 1 0 1 0" size="0.004"
                              rgba="0 1 0 1"/>
                        <!-- Proximity sensors of Figure 19; a sensor looks along its site's +z. -->
                        <site name="prox1" pos="0 -0.05 0.045" zaxis="0 -1 0" size="0.004" rgba="1 0 0 1"/>
                        <site name="prox2" pos="0 0.05 0.045" zaxis="0 1 0" size="0.004" rgba="1 0 0 1"/>
                        <site name="prox3" pos="-0.025 0 0.045" zaxis="-1 0 0" size="0.004" rgba="1 0 0 1"/>
                        <site name="prox4" pos="0.025 0 0.045" zaxis="1 0 0" size="0.004" rgba="1 0 0 1"/>
                        <body name="finger_left" pos="0 0 0.06">
                          <joint name="finger_left" type="slide" axis="0 1 0" range="0 0.0275"
                                 limited="true" damping="5" armature="0.01"/>
                          <inertial pos="0 0.01 0.035" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                          <geom class="gripper" size="0.0125 0.006 0.035" pos="0 0.01 0.035"/>
                          <geom name="pad_left" class="pad" size="0.010" pos="0 0.010 0.055"/>
                          <site name="pad_left" pos="0 0 0.055" xyaxes="0 0 1 -1 0 0" size="0.003"/>
                        </body>
                        <body name="finger_right" pos="0 0 0.06">
                          <joint name="finger_right" type="slide" axis="0 -1 0" range="0 0.0275"
                                 limited="true" damping="5" armature="0.01"/>
                          <inertial pos="0 -0.01 0.035" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                          <geom class="gripper" size="0.0125 0.006 0.035" pos="0 -0.01 0.035"/>
                          <geom name="pad_right" class="pad" size="0.010" pos="0 -0.010 0.055"/>
                          <site name="pad_right" pos="0 0 0.055" xyaxes="0 0 1 1 0 0" size="0.003"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Links up to three apart overlap at their joints in the simplified capsule geometry; the
       planner's self-collision check (not the physics) keeps them apart. -->
  <contact>
    <exclude body1="finger_left" body2="finger_right"/>
    <exclude body1="base_link" body2="link_s"/>
    <exclude body1="base_link" body2="link_l"/>
    <exclude body1="base_link" body2="link_e"/>
    <exclude body1="link_s" body2="link_l"/>
    <exclude body1="link_s" body2="link_e"/>
    <exclude body1="link_s" body2="link_u"/>
    <exclude body1="link_l" body2="link_e"/>
    <exclude body1="link_l" body2="link_u"/>
    <exclude body1="link_l" body2="link_r"/>
    <exclude body1="link_e" body2="link_u"/>
    <exclude body1="link_e" body2="link_r"/>
    <exclude body1="link_e" body2="link_b"/>
    <exclude body1="link_u" body2="link_r"/>
    <exclude body1="link_u" body2="link_b"/>
    <exclude body1="link_u" body2="link_t"/>
    <exclude body1="link_r" body2="link_b"/>
    <exclude body1="link_r" body2="link_t"/>
    <exclude body1="link_r" body2="gripper"/>
    <exclude body1="link_b" body2="link_t"/>
    <exclude body1="link_b" body2="gripper"/>
    <exclude body1="link_t" body2="gripper"/>
  </contact>

  <!-- The fingers ride one drive, as on a parallel gripper's belt or rack: they stay symmetric, so
       a held product cannot drift along the grasp axis when the squeeze is force-controlled. -->
  <equality>
    <joint name="finger_coupling" joint1="finger_left" joint2="finger_right" polycoef="0 1 0 0 0"
           solref="0.005 1"/>
  </equality>

  <!-- Joint servos: PD on the commanded position (force = kp (q_cmd - q) - kv qdot), torque
       limited; the backend adds gravity compensation as the robot controller does. -->
  <actuator>
    <general name="S" joint="S" class="arm" gainprm="3000" biasprm="0 -3000 -80" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true" forcerange="-150 150"/>
    <general name="L" joint="L" class="arm" gainprm="3000" biasprm="0 -3000 -80" ctrllimited="true" ctrlrange="-1.9199 1.9199" forcelimited="true" forcerange="-150 150"/>
    <general name="E" joint="E" class="arm" gainprm="3000" biasprm="0 -3000 -80" ctrllimited="true" ctrlrange="-2.9671 2.9671" forcelimited="true" forcerange="-100 100"/>
    <general name="U" joint="U" class="arm" gainprm="3000" biasprm="0 -3000 -80" ctrllimited="true" ctrlrange="-1.5708 2.0071" forcelimited="true" forcerange="-100 100"/>
    <general name="R" joint="R" class="wrist" gainprm="1000" biasprm="0 -1000 -20" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true" forcerange="-40 40"/>
    <general name="B" joint="B" class="wrist" gainprm="1000" biasprm="0 -1000 -20" ctrllimited="true" ctrlrange="-1.9199 1.9199" forcelimited="true" forcerange="-40 40"/>
    <general name="T" joint="T" class="wrist" gainprm="1000" biasprm="0 -1000 -20" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true" forcerange="-20 20"/>
    <!-- Finger drives: force motors; the backend closes the opening or grasp-force loop. -->
    <motor name="finger_left" joint="finger_left" ctrllimited="true" ctrlrange="-40 40"/>
    <motor name="finger_right" joint="finger_right" ctrllimited="true" ctrlrange="-40 40"/>
  </actuator>

  <!-- Max joint speeds [rad/s] (datasheet): S L E U R 200 deg/s, B 230 deg/s, T 350 deg/s. -->
  <custom>
    <numeric name="max_velocity" data="3.4907 3.4907 3.4907 3.4907 3.4907 4.0143 6.1087"/>
  </custom>
</mujoco>
