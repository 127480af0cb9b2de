<!-- mjxwalk model: biped_fitted.xml, the fitted robot, with K0 = 0.286335, contact_dampratio = 0.962209, contact_timeconst = 0.01855, friction = 0.903847, hip_armature = 0.0024631, hip_kp = 15, hip_torque = 3.62931, joint_damping = 0.020547, kappa_ref = 16.5552, knee_armature = 0.002, knee_kp = 19.5733, knee_torque = 4, push_z = 0.307412, sole_radius = 0.0412452, torso_com_z = -0.0973566, torso_iyy = 0.00818061
  {"contact_dampratio": 0.962208914756775, "contact_timeconst": 0.01855000340938568, "friction": 0.9038474321365356, "hip_armature": 0.0024630972445011143, "hip_torque": 3.6293091773986816, "joint_damping": 0.020546984672546387, "knee_armature": 0.002, "knee_torque": 4.0, "push_z": 0.3074123442173004, "sole_radius": 0.04124518267810345, "torso_com_z": -0.09735655307769775, "torso_iyy": 0.008180606171488762, "K0": 0.28633456826210024, "kappa_ref": 16.555185675621033, "knee_kp": 19.573285698890686, "hip_kp": 15.0} -->
<mujoco model="biped5">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" gravity="0 0 -9.81" />
  <default>
    <joint damping="0.0205469847" />
    <geom contype="0" conaffinity="0" friction="1.0 0.005 0.0001" rgba="0.7 0.7 0.75 1" />
    <default class="sole">
      <geom type="sphere" size="0.0412451827" contype="1" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1" solref="0.0185500034 0.962208915" solimp="0.9 0.95 0.001 0.5 2" />
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".85 .85 .85" rgb2=".7 .7 .7" width="256" height="256" />
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0" />
  </asset>

  <custom><numeric name="mjxwalk:K0" data="0.286334568" /><numeric name="mjxwalk:hip_kp" data="15" /><numeric name="mjxwalk:kappa_ref" data="16.5551857" /><numeric name="mjxwalk:knee_kp" data="19.5732857" /></custom><worldbody>
    <light pos="0 -2 3" dir="0 1 -1" directional="true" />
    
    <geom name="floor" type="plane" size="50 2 0.1" material="grid" contype="1" conaffinity="1" condim="3" priority="1" solref="0.0185500034 0.962208915" solimp="0.9 0.95 0.001 0.5 2" friction="0.903847432 0.005 0.0001" />
    <body name="torso" pos="0 0 0.44">
      <camera name="side" mode="trackcom" pos="0 -1.6 0.1" xyaxes="1 0 0 0 0 1" />
      <joint name="rootx" type="slide" axis="1 0 0" damping="0" armature="0" />
      <joint name="rootz" type="slide" axis="0 0 1" damping="0" armature="0" />
      <joint name="rooty" type="hinge" axis="0 1 0" damping="0" armature="0" />
      <inertial pos="0 0 -0.0973565531" mass="2.0" diaginertia="0.00818060617 0.00818060617 0.00227" />
      <geom name="torso" type="box" size="0.05 0.03 0.1" pos="0 0 0.1" mass="0" rgba="0.3 0.4 0.7 1" />
      <site name="hip" pos="0 0 0" size="0.01" />
      
      <site name="push" pos="0 0 0.307412344" size="0.012" />

      <body name="lthigh" pos="0 0.04 0">
        <joint name="lhip" type="hinge" axis="0 -1 0" armature="0.00246309724" />
        <geom name="lthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.8 0.3 0.3 1" />
        <body name="lshank" pos="0 0 -0.2">
          <joint name="lknee" type="hinge" axis="0 1 0" armature="0.002" range="-0.1 2.2" />
          <geom name="lshank" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.01" mass="0.04" rgba="0.8 0.3 0.3 1" />
          <geom name="lsole" class="sole" pos="0 0 -0.2" mass="0.01" />
          <site name="lsole" pos="0 0 -0.2" size="0.105" />
        </body>
      </body>

      <body name="rthigh" pos="0 -0.04 0">
        <joint name="rhip" type="hinge" axis="0 -1 0" armature="0.00246309724" />
        <geom name="rthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.3 0.6 0.3 1" />
        <body name="rshank" pos="0 0 -0.2">
          <joint name="rknee" type="hinge" axis="0 1 0" armature="0.002" range="-0.1 2.2" />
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
    <motor name="lhip" joint="lhip" gear="1" ctrlrange="-3.62930918 3.62930918" />
    <motor name="lknee" joint="lknee" gear="2" ctrlrange="-2 2" />
    <motor name="rhip" joint="rhip" gear="1" ctrlrange="-3.62930918 3.62930918" />
    <motor name="rknee" joint="rknee" gear="2" ctrlrange="-2 2" />
  </actuator>

  <sensor>
    <touch name="lfoot" site="lsole" />
    <touch name="rfoot" site="rsole" />
  </sensor>
</mujoco>
