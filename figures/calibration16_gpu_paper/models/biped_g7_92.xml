<!-- mjxwalk model: biped_fitted.xml, the fitted robot, with K0 = 0.542574, contact_dampratio = 0.913603, contact_timeconst = 0.0203365, friction = 0.88555, hip_armature = 0.00297, hip_kp = 16.0563, hip_torque = 3.83746, joint_damping = 0.00971429, kappa_ref = 15.1535, knee_armature = 0.00419396, knee_kp = 19.9111, knee_torque = 4, push_z = 0.320787, sole_radius = 0.0450552, torso_com_z = -0.11472, torso_iyy = 0.0074858
  {"contact_dampratio": 0.913602563738823, "contact_timeconst": 0.020336487650871277, "friction": 0.8855504393577576, "hip_armature": 0.002969995588064194, "hip_torque": 3.837460994720459, "joint_damping": 0.009714292287826538, "knee_armature": 0.0041939629316329954, "knee_torque": 4.0, "push_z": 0.32078691124916076, "sole_radius": 0.045055185258388517, "torso_com_z": -0.11471954703330994, "torso_iyy": 0.007485797055065632, "K0": 0.5425741672515869, "kappa_ref": 15.153483033180237, "knee_kp": 19.91109311580658, "hip_kp": 16.056294292211533} -->
<mujoco model="biped5">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" gravity="0 0 -9.81" />
  <default>
    <joint damping="0.00971429229" />
    <geom contype="0" conaffinity="0" friction="1.0 0.005 0.0001" rgba="0.7 0.7 0.75 1" />
    <default class="sole">
      <geom type="sphere" size="0.0450551853" contype="1" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1" solref="0.0203364877 0.913602564" solimp="0.9 0.95 0.001 0.5 2" />
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".85 .85 .85" rgb2=".7 .7 .7" width="256" height="256" />
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0" />
  </asset>

  <custom><numeric name="mjxwalk:K0" data="0.542574167" /><numeric name="mjxwalk:hip_kp" data="16.0562943" /><numeric name="mjxwalk:kappa_ref" data="15.153483" /><numeric name="mjxwalk:knee_kp" data="19.9110931" /></custom><worldbody>
    <light pos="0 -2 3" dir="0 1 -1" directional="true" />
    
    <geom name="floor" type="plane" size="50 2 0.1" material="grid" contype="1" conaffinity="1" condim="3" priority="1" solref="0.0203364877 0.913602564" solimp="0.9 0.95 0.001 0.5 2" friction="0.885550439 0.005 0.0001" />
    <body name="torso" pos="0 0 0.44">
      <camera name="side" mode="trackcom" pos="0 -1.6 0.1" xyaxes="1 0 0 0 0 1" />
      <joint name="rootx" type="slide" axis="1 0 0" damping="0" armature="0" />
      <joint name="rootz" type="slide" axis="0 0 1" damping="0" armature="0" />
      <joint name="rooty" type="hinge" axis="0 1 0" damping="0" armature="0" />
      <inertial pos="0 0 -0.114719547" mass="2.0" diaginertia="0.00748579706 0.00748579706 0.00227" />
      <geom name="torso" type="box" size="0.05 0.03 0.1" pos="0 0 0.1" mass="0" rgba="0.3 0.4 0.7 1" />
      <site name="hip" pos="0 0 0" size="0.01" />
      
      <site name="push" pos="0 0 0.320786911" size="0.012" />

      <body name="lthigh" pos="0 0.04 0">
        <joint name="lhip" type="hinge" axis="0 -1 0" armature="0.00296999559" />
        <geom name="lthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.8 0.3 0.3 1" />
        <body name="lshank" pos="0 0 -0.2">
          <joint name="lknee" type="hinge" axis="0 1 0" armature="0.00419396293" range="-0.1 2.2" />
          <geom name="lshank" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.01" mass="0.04" rgba="0.8 0.3 0.3 1" />
          <geom name="lsole" class="sole" pos="0 0 -0.2" mass="0.01" />
          <site name="lsole" pos="0 0 -0.2" size="0.105" />
        </body>
      </body>

      <body name="rthigh" pos="0 -0.04 0">
        <joint name="rhip" type="hinge" axis="0 -1 0" armature="0.00296999559" />
        <geom name="rthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.3 0.6 0.3 1" />
        <body name="rshank" pos="0 0 -0.2">
          <joint name="rknee" type="hinge" axis="0 1 0" armature="0.00419396293" range="-0.1 2.2" />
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
    <motor name="lhip" joint="lhip" gear="1" ctrlrange="-3.83746099 3.83746099" />
    <motor name="lknee" joint="lknee" gear="2" ctrlrange="-2 2" />
    <motor name="rhip" joint="rhip" gear="1" ctrlrange="-3.83746099 3.83746099" />
    <motor name="rknee" joint="rknee" gear="2" ctrlrange="-2 2" />
  </actuator>

  <sensor>
    <touch name="lfoot" site="lsole" />
    <touch name="rfoot" site="rsole" />
  </sensor>
</mujoco>
