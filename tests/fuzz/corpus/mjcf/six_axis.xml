<!-- A generic six-axis arm with a UR5-like layout (shoulder offset along y, parallel shoulder,
     elbow and wrist-1 axes; link lengths 0.425 m and 0.392 m), not a real product, carrying the
     same sensorized parallel gripper as sia5f.xml (copied: MuJoCo 2.2.2 resolves an include inside
     an included file against the top-level model's folder, so the gripper cannot be shared). It
     exists to prove that nothing in restock assumes the SIA5F (docs/world.md, "Robots"). Masses and
     speed limits are UR5-like (180 deg/s on every joint). Angles in degrees, lengths in metres. -->
<mujoco model="six_axis">
  <default>
    <default class="six_arm">
      <joint type="hinge" limited="true" damping="2" armature="0.5"/>
      <geom type="capsule" group="1" contype="1" conaffinity="1" rgba="0.55 0.6 0.66 1"
            friction="0.5 0.005 0.0001"/>
      <general biastype="affine"/>
    </default>
    <default class="six_wrist">
      <joint type="hinge" limited="true" damping="0.5" armature="0.1"/>
      <geom type="capsule" group="1" contype="1" conaffinity="1" rgba="0.55 0.6 0.66 1"/>
      <general biastype="affine"/>
    </default>
    <default class="gripper">
      <geom type="box" group="2" contype="1" conaffinity="1" rgba="0.25 0.25 0.27 1"/>
    </default>
    <!-- The soft pad of sia5f.xml (its comment explains every value). -->
    <default class="pad">
      <geom type="sphere" group="2" contype="1" conaffinity="1" condim="6"
            friction="0.1 0.003 0.0001" solref="0.004 1" solimp="0.9 0.99 0.002 0.5 2"
            solmix="1000" rgba="0.9 0.55 0.1 1"/>
    </default>
  </default>

  <worldbody>
    <body name="six_base" pos="0 0 0">
      <geom class="six_arm" type="cylinder" size="0.08 0.1" pos="0 0 0.1" rgba="0.3 0.3 0.32 1"/>
      <inertial pos="0 0 0.1" mass="4" diaginertia="0.02 0.02 0.015"/>
      <body name="shoulder" pos="0 0 0.289">
        <joint name="j1" class="six_arm" axis="0 0 1" range="-180 180"/>
        <inertial pos="0 0.03 0" mass="3.7" diaginertia="0.015 0.015 0.01"/>
        <geom class="six_arm" fromto="0 0 -0.08 0 0 0.03" size="0.06"/>
        <geom class="six_arm" fromto="0 0 0 0 0.10 0" size="0.055"/>
        <body name="upper_arm" pos="0 0.136 0">
          <joint name="j2" class="six_arm" axis="0 1 0" range="-180 180"/>
          <inertial pos="0 0 0.21" mass="8.4" diaginertia="0.13 0.13 0.015"/>
          <geom class="six_arm" fromto="0 0 0 0 0 0.425" size="0.05"/>
          <body name="forearm" pos="0 -0.12 0.425">
            <joint name="j3" class="six_arm" axis="0 1 0" range="-165 165"/>
            <inertial pos="0 0 0.2" mass="2.3" diaginertia="0.03 0.03 0.004"/>
            <geom class="six_arm" fromto="0 0 0 0 0 0.392" size="0.04"/>
            <body name="wrist1" pos="0 0 0.392">
              <joint name="j4" class="six_wrist" axis="0 1 0" range="-180 180"/>
              <inertial pos="0 0.05 0" mass="1.2" diaginertia="0.002 0.002 0.002"/>
              <geom class="six_wrist" fromto="0 0 0 0 0.07 0" size="0.035"/>
              <body name="wrist2" pos="0 0.093 0">
                <joint name="j5" class="six_wrist" axis="0 0 1" range="-180 180"/>
                <inertial pos="0 0 0.05" mass="1.2" diaginertia="0.002 0.002 0.002"/>
                <geom class="six_wrist" fromto="0 0 0.02 0 0 0.07" size="0.035"/>
                <body name="wrist3" pos="0 0 0.095">
                  <joint name="j6" class="six_wrist" axis="0 1 0" range="-180 180"/>
                  <inertial pos="0 0.04 0" mass="0.2" diaginertia="0.0002 0.0002 0.0002"/>
                  <geom class="six_wrist" type="cylinder" fromto="0 0.0 0 0 0.07 0" size="0.032"/>
                  <!-- flange: z along the last axis; the gripper of sia5f.xml from here on -->
                  <body name="flange" pos="0 0.082 0" xyaxes="1 0 0 0 0 -1">
                    <site name="flange" size="0.005" rgba="1 0 0 1"/>
                    <body name="six_gripper" pos="0 0 0">
                      <inertial pos="0 0 0.03" mass="0.8" diaginertia="0.0008 0.0008 0.0005"/>
                      <geom class="gripper" size="0.025 0.05 0.03" pos="0 0 0.03"/>
                      <site name="six_tcp" pos="0 0 0.115" xyaxes="0 0 1 0 1 0" size="0.004" rgba="0 1 0 1"/>
                      <site name="range_front" pos="0 -0.05 0.045" zaxis="0 -1 0" size="0.004" rgba="1 0 0 1"/>
                      <site name="range_back" pos="0 0.05 0.045" zaxis="0 1 0" size="0.004" rgba="1 0 0 1"/>
                      <site name="range_left" pos="-0.025 0 0.045" zaxis="-1 0 0" size="0.004" rgba="1 0 0 1"/>
                      <site name="range_right" pos="0.025 0 0.045" zaxis="1 0 0" size="0.004" rgba="1 0 0 1"/>
                      <body name="jaw_a" pos="0 0 0.06">
                        <joint name="jaw_a" type="slide" axis="0 1 0" range="0 0.0275"
                               limited="true" damping="5" armature="0.01"/>
                        <inertial pos="0 0.01 0.035" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                        <geom class="gripper" size="0.0125 0.006 0.035" pos="0 0.01 0.035"/>
                        <geom name="soft_a" class="pad" size="0.010" pos="0 0.010 0.055"/>
                        <site name="soft_a" pos="0 0 0.055" xyaxes="0 0 1 -1 0 0" size="0.003"/>
                      </body>
                      <body name="jaw_b" pos="0 0 0.06">
                        <joint name="jaw_b" type="slide" axis="0 -1 0" range="0 0.0275"
                               limited="true" damping="5" armature="0.01"/>
                        <inertial pos="0 -0.01 0.035" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                        <geom class="gripper" size="0.0125 0.006 0.035" pos="0 -0.01 0.035"/>
                        <geom name="soft_b" class="pad" size="0.010" pos="0 -0.010 0.055"/>
                        <site name="soft_b" pos="0 0 0.055" xyaxes="0 0 1 1 0 0" size="0.003"/>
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

  <!-- Links up to two joints apart overlap at their joints (and the gripper with the wrist); the
       planner's self-collision check keeps the rest apart (self_collision_exclusion: 2). -->
  <contact>
    <exclude body1="jaw_a" body2="jaw_b"/>
    <exclude body1="six_base" body2="shoulder"/>
    <exclude body1="six_base" body2="upper_arm"/>
    <exclude body1="shoulder" body2="upper_arm"/>
    <exclude body1="shoulder" body2="forearm"/>
    <exclude body1="upper_arm" body2="forearm"/>
    <exclude body1="upper_arm" body2="wrist1"/>
    <exclude body1="forearm" body2="wrist1"/>
    <exclude body1="forearm" body2="wrist2"/>
    <exclude body1="wrist1" body2="wrist2"/>
    <exclude body1="wrist1" body2="wrist3"/>
    <exclude body1="wrist1" body2="six_gripper"/>
    <exclude body1="wrist2" body2="wrist3"/>
    <exclude body1="wrist2" body2="six_gripper"/>
    <exclude body1="wrist3" body2="six_gripper"/>
  </contact>

  <equality>
    <joint name="jaw_coupling" joint1="jaw_a" joint2="jaw_b" polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <!-- Joint servos as in sia5f.xml: PD on the commanded position, torque limited (UR5: 150 N m
       for the big joints, 28 N m for the wrists); the backend adds gravity compensation. -->
  <actuator>
    <general name="j1" joint="j1" class="six_arm" gainprm="3000" biasprm="0 -3000 -80" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true" forcerange="-150 150"/>
    <general name="j2" joint="j2" class="six_arm" gainprm="3000" biasprm="0 -3000 -80" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true" forcerange="-150 150"/>
    <general name="j3" joint="j3" class="six_arm" gainprm="3000" biasprm="0 -3000 -80" ctrllimited="true" ctrlrange="-2.8798 2.8798" forcelimited="true" forcerange="-150 150"/>
    <general name="j4" joint="j4" class="six_wrist" gainprm="1000" biasprm="0 -1000 -20" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true" forcerange="-28 28"/>
    <general name="j5" joint="j5" class="six_wrist" gainprm="1000" biasprm="0 -1000 -20" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true" forcerange="-28 28"/>
    <general name="j6" joint="j6" class="six_wrist" gainprm="1000" biasprm="0 -1000 -20" ctrllimited="true" ctrlrange="-3.1416 3.1416" forcelimited="true" forcerange="-28 28"/>
    <motor name="jaw_a" joint="jaw_a" ctrllimited="true" ctrlrange="-40 40"/>
    <motor name="jaw_b" joint="jaw_b" ctrllimited="true" ctrlrange="-40 40"/>
  </actuator>

  <custom>
    <numeric name="max_velocity" data="3.1416 3.1416 3.1416 3.1416 3.1416 3.1416"/>
  </custom>
</mujoco>
