<!-- A second arm for the kinematics tests: six revolute joints with a UR5-like layout (shoulder
     offset along y, parallel elbow and wrist-1 axes), one link turned by a quaternion, angles in
     radians. Not a real product; only its kinematics matter. -->
<mujoco model="arm6">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <body name="base" pos="0.1 -0.2 0.05" euler="0 0 0.3">
      <geom type="cylinder" size="0.06 0.04"/>
      <body name="shoulder" pos="0 0 0.089">
        <joint name="j1" axis="0 0 1" range="-6.28 6.28"/>
        <geom type="capsule" fromto="0 0 0 0 0.13 0" size="0.05"/>
        <body name="upper_arm" pos="0 0.136 0">
          <joint name="j2" axis="0 1 0" range="-3.14 3.14"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.425" size="0.045"/>
          <body name="forearm" pos="0 -0.12 0.425" quat="0.9659258 0 0.258819 0">
            <joint name="j3" axis="0 1 0" range="-3.14 3.14"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.392" size="0.04"/>
            <body name="wrist1" pos="0 0 0.392">
              <joint name="j4" axis="0 1 0" range="-6.28 6.28" pos="0 0 0.01"/>
              <geom type="capsule" fromto="0 0 0 0 0.09 0" size="0.035"/>
              <body name="wrist2" pos="0 0.093 0">
                <joint name="j5" axis="0 0 1" range="-6.28 6.28"/>
                <geom type="capsule" fromto="0 0 0 0 0 0.09" size="0.035"/>
                <body name="wrist3" pos="0 0 0.095">
                  <joint name="j6" axis="0 1 0" range="-6.28 6.28"/>
                  <geom type="cylinder" fromto="0 0 0 0 0.08 0" size="0.03"/>
                  <site name="tool" pos="0 0.082 0" zaxis="0 1 0"/>
                  <site name="side" pos="0.03 0.04 0" zaxis="1 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
