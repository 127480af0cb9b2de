<!-- mjxwalk model: biped_fitted.xml, the fitted robot, with K0 = 0.538586, contact_dampratio = 0.936449, contact_timeconst = 0.0198697, friction = 0.889964, hip_armature = 0.00168196, hip_kp = 16.3641, hip_torque = 3.51016, joint_damping = 0.000499433, kappa_ref = 11.0617, knee_armature = 0.00258396, knee_kp = 19.5301, knee_torque = 3.92557, push_z = 0.331894, sole_radius = 0.0434338, torso_com_z = -0.110324, torso_iyy = 0.00789575
  {"contact_dampratio": 0.936449, "contact_timeconst": 0.0198697, "friction": 0.889964, "hip_armature": 0.00168196, "hip_torque": 3.51016, "joint_damping": 0.000499433, "knee_armature": 0.00258396, "knee_torque": 3.92557, "push_z": 0.331894, "sole_radius": 0.0434338, "torso_com_z": -0.110324, "torso_iyy": 0.00789575, "K0": 0.538586, "kappa_ref": 11.0617, "knee_kp": 19.5301, "hip_kp": 16.3641} -->
<mujoco model="biped5">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" gravity="0 0 -9.81" />
  <default>
    <joint damping="0.000499433" />
    <geom contype="0" conaffinity="0" friction="1.0 0.005 0.0001" rgba="0.7 0.7 0.75 1" />
    <default class="sole">
      <geom type="sphere" size="0.0434338" contype="1" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1" solref="0.0198697 0.936449" solimp="0.9 0.95 0.001 0.5 2" />
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".85 .85 .85" rgb2=".7 .7 .7" width="256" height="256" />
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0" />
  </asset>

  <custom><numeric name="mjxwalk:K0" data="0.538586" /><numeric name="mjxwalk:hip_kp" data="16.3641" /><numeric name="mjxwalk:kappa_ref" data="11.0617" /><numeric name="mjxwalk:knee_kp" data="19.5301" /></custom><worldbody>
    <light pos="0 -2 3" dir="0 1 -1" directional="true" />
    
    <geom name="floor" type="plane" size="50 2 0.1" material="grid" contype="1" conaffinity="1" condim="3" priority="1" solref="0.0198697 0.936449" solimp="0.9 0.95 0.001 0.5 2" friction="0.889964 0.005 0.0001" />
    <body name="torso" pos="0 0 0.44">
      <camera name="side" mode="trackcom" pos="0 -1.6 0.1" xyaxes="1 0 0 0 0 1" />
      <joint name="rootx" type="slide" axis="1 0 0" damping="0" armature="0" />
      <joint name="rootz" type="slide" axis="0 0 1" damping="0" armature="0" />
      <joint name="rooty" type="hinge" axis="0 1 0" damping="0" armature="0" />
      <inertial pos="0 0 -0.110324" mass="2.0" diaginertia="0.00789575 0.00789575 0.00227" />
      <geom name="torso" type="box" size="0.05 0.03 0.1" pos="0 0 0.1" mass="0" rgba="0.3 0.4 0.7 1" />
      <site name="hip" pos="0 0 0" size="0.01" />
      
      <site name="push" pos="0 0 0.331894" size="0.012" />

      <body name="lthigh" pos="0 0.04 0">
        <joint name="lhip" type="hinge" axis="0 -1 0" armature="0.00168196" />
        <geom name="lthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.8 0.3 0.3 1" />
        <body name="lshank" pos="0 0 -0.2">
          <joint name="lknee" type="hinge" axis="0 1 0" armature="0.00258396" range="-0.1 2.2" />
          <geom name="lshank" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.01" mass="0.04" rgba="0.8 0.3 0.3 1" />
          <geom name="lsole" class="sole" pos="0 0 -0.2" mass="0.01" />
          <site name="lsole" pos="0 0 -0.2" size="0.105" />
        </body>
      </body>

      <body name="rthigh" pos="0 -0.04 0">
        <joint name="rhip" type="hinge" axis="0 -1 0" armature="0.00168196" />
        <geom name="rthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.3 0.6 0.3 1" />
        <body name="rshank" pos="0 0 -0.2">
          <joint name="rknee" type="hinge" axis="0 1 0" armature="0.00258396" range="-0.1 2.2" />
          <geom name="rshank" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.01" mass="0.04" rgba="0.3 0.6 0.3 1" />
          <geom name="rsole" class="sole" pos="0 0 -0.2" mass="0.01" />
          <site name="rsole" pos="0 0 -0.2" size="0.105" />
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    
    <exclude body1="lshank" body2="rshank" />
  </contact>

  <actuator>
    <motor name="lhip" joint="lhip" gear="1" ctrlrange="-3.51016 3.51016" />
    <motor name="lknee" joint="lknee" gear="2" ctrlrange="-1.962785 1.962785" />
    <motor name="rhip" joint="rhip" gear="1" ctrlrange="-3.51016 3.51016" />
    <motor name="rknee" joint="rknee" gear="2" ctrlrange="-1.962785 1.962785" />
  </actuator>

  <sensor>
    <touch name="lfoot" site="lsole" />
    <touch name="rfoot" site="rsole" />
  </sensor>
</mujoco>
