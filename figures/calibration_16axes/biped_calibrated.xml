<!-- mjxwalk calibrate sweeps/calibrate16_cpu.toml: best of 128 candidates, loss 0.5195 (0.2396 scored again)
  {"contact_dampratio": 1.0179733961820603, "contact_timeconst": 0.01946518975496292, "friction": 0.8769227266311646, "hip_armature": 0.002286837622523308, "hip_torque": 3.936080515384674, "joint_damping": 0.008137529492378235, "knee_armature": 0.002904451698064804, "knee_torque": 3.9723636507987976, "push_z": 0.32914090156555176, "sole_radius": 0.04360342510044575, "torso_com_z": -0.11271117508411409, "torso_iyy": 0.008105128191411496, "K0": 0.5486204385757447, "kappa_ref": 17.375767707824707, "knee_kp": 19.673171877861023, "hip_kp": 17.74860382080078} -->
<mujoco model="biped5">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" gravity="0 0 -9.81" />
  <default>
    <joint damping="0.00813752949" />
    <geom contype="0" conaffinity="0" friction="1.0 0.005 0.0001" rgba="0.7 0.7 0.75 1" />
    <default class="sole">
      <geom type="sphere" size="0.0436034251" contype="1" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1" solref="0.0194651898 1.0179734" solimp="0.9 0.95 0.001 0.5 2" />
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".85 .85 .85" rgb2=".7 .7 .7" width="256" height="256" />
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0" />
  </asset>

  <custom><numeric name="mjxwalk:K0" data="0.548620439" /><numeric name="mjxwalk:hip_kp" data="17.7486038" /><numeric name="mjxwalk:kappa_ref" data="17.3757677" /><numeric name="mjxwalk:knee_kp" data="19.6731719" /></custom><worldbody>
    <light pos="0 -2 3" dir="0 1 -1" directional="true" />
    
    <geom name="floor" type="plane" size="50 2 0.1" material="grid" contype="1" conaffinity="1" condim="3" priority="1" solref="0.0194651898 1.0179734" solimp="0.9 0.95 0.001 0.5 2" friction="0.876922727 0.005 0.0001" />
    <body name="torso" pos="0 0 0.44">
      <camera name="side" mode="trackcom" pos="0 -1.6 0.1" xyaxes="1 0 0 0 0 1" />
      <joint name="rootx" type="slide" axis="1 0 0" damping="0" armature="0" />
      <joint name="rootz" type="slide" axis="0 0 1" damping="0" armature="0" />
      <joint name="rooty" type="hinge" axis="0 1 0" damping="0" armature="0" />
      <inertial pos="0 0 -0.112711175" mass="2.0" diaginertia="0.00810512819 0.00810512819 0.00227" />
      <geom name="torso" type="box" size="0.05 0.03 0.1" pos="0 0 0.1" mass="0" rgba="0.3 0.4 0.7 1" />
      <site name="hip" pos="0 0 0" size="0.01" />
      
      <site name="push" pos="0 0 0.329140902" size="0.012" />

      <body name="lthigh" pos="0 0.04 0">
        <joint name="lhip" type="hinge" axis="0 -1 0" armature="0.00228683762" />
        <geom name="lthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.8 0.3 0.3 1" />
        <body name="lshank" pos="0 0 -0.2">
          <joint name="lknee" type="hinge" axis="0 1 0" armature="0.0029044517" range="-0.1 2.2" />
          <geom name="lshank" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.01" mass="0.04" rgba="0.8 0.3 0.3 1" />
          <geom name="lsole" class="sole" pos="0 0 -0.2" mass="0.01" />
          <site name="lsole" pos="0 0 -0.2" size="0.105" />
        </body>
      </body>

      <body name="rthigh" pos="0 -0.04 0">
        <joint name="rhip" type="hinge" axis="0 -1 0" armature="0.00228683762" />
        <geom name="rthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.3 0.6 0.3 1" />
        <body name="rshank" pos="0 0 -0.2">
          <joint name="rknee" type="hinge" axis="0 1 0" armature="0.0029044517" range="-0.1 2.2" />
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
    <motor name="lhip" joint="lhip" gear="1" ctrlrange="-3.93608052 3.93608052" />
    <motor name="lknee" joint="lknee" gear="2" ctrlrange="-1.98618183 1.98618183" />
    <motor name="rhip" joint="rhip" gear="1" ctrlrange="-3.93608052 3.93608052" />
    <motor name="rknee" joint="rknee" gear="2" ctrlrange="-1.98618183 1.98618183" />
  </actuator>

  <sensor>
    <touch name="lfoot" site="lsole" />
    <touch name="rfoot" site="rsole" />
  </sensor>
</mujoco>
