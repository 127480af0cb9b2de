<!-- biped7: the shipped (fitted) 5-link biped with a foot on each leg, 7 links: mjxwalk's own variant, not a
  published robot. It exists to run a leg of three joints (hip, knee, ankle) through the same core: each
  shank is 0.17 m to an ankle hinge (axis -y: dorsiflexion, toes up, > 0), and each foot is a 0.02 kg
  capsule sole of radius 0.02 m from 0.03 m behind the ankle to 0.03 m ahead of it, its bottom 0.2 m below
  the knee as the shipped sole's is. Every other value is biped_fitted.xml's. The card is card.toml. -->
<mujoco model="biped7">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" gravity="0 0 -9.81" />
  <default>
    <joint damping="0.01" />
    <geom contype="0" conaffinity="0" friction="1.0 0.005 0.0001" rgba="0.7 0.7 0.75 1" />
    <default class="foot">
      <geom type="capsule" size="0.02" contype="1" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1" solref="0.0186691645 1" solimp="0.9 0.95 0.001 0.5 2" />
    </default>
    <default class="sole">
      <geom type="sphere" size="0.0441106586" contype="1" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1" solref="0.0186691645 1" solimp="0.9 0.95 0.001 0.5 2" />
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".85 .85 .85" rgb2=".7 .7 .7" width="256" height="256" />
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0" />
  </asset>

  <worldbody>
    <light pos="0 -2 3" dir="0 1 -1" directional="true" />
    
    <geom name="floor" type="plane" size="50 2 0.1" material="grid" contype="1" conaffinity="1" condim="3" priority="1" solref="0.0186691645 1" solimp="0.9 0.95 0.001 0.5 2" friction="0.895161515 0.005 0.0001" />
    <body name="torso" pos="0 0 0.44">
      <camera name="side" mode="trackcom" pos="0 -1.6 0.1" xyaxes="1 0 0 0 0 1" />
      <joint name="rootx" type="slide" axis="1 0 0" damping="0" armature="0" />
      <joint name="rootz" type="slide" axis="0 0 1" damping="0" armature="0" />
      <joint name="rooty" type="hinge" axis="0 1 0" damping="0" armature="0" />
      <inertial pos="0 0 -0.114709898" mass="2.0" diaginertia="0.008 0.008 0.00227" />
      <geom name="torso" type="box" size="0.05 0.03 0.1" pos="0 0 0.1" mass="0" rgba="0.3 0.4 0.7 1" />
      <site name="hip" pos="0 0 0" size="0.01" />
      
      <site name="push" pos="0 0 0.318515601" size="0.012" />

      <body name="lthigh" pos="0 0.04 0">
        <joint name="lhip" type="hinge" axis="0 -1 0" armature="0.002" />
        <geom name="lthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.8 0.3 0.3 1" />
        <body name="lshank" pos="0 0 -0.2">
          <joint name="lknee" type="hinge" axis="0 1 0" armature="0.004" range="-0.1 2.2" />
          <geom name="lshank" type="capsule" fromto="0 0 0 0 0 -0.17" size="0.01" mass="0.04" rgba="0.8 0.3 0.3 1" />
          <body name="lfoot" pos="0 0 -0.17">
            <joint name="lankle" type="hinge" axis="0 -1 0" armature="0.001" range="-0.8 0.8" />
            <geom name="lankle" type="capsule" fromto="0 0 0 0 0 -0.01" size="0.008" mass="0.005" rgba="0.8 0.3 0.3 1" />
            <geom name="lsole" class="foot" fromto="-0.03 0 -0.01 0.03 0 -0.01" mass="0.02" />
            <site name="lsole" pos="0.015 0 -0.01" size="0.07" />
          </body>
        </body>
      </body>

      <body name="rthigh" pos="0 -0.04 0">
        <joint name="rhip" type="hinge" axis="0 -1 0" armature="0.002" />
        <geom name="rthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.3 0.6 0.3 1" />
        <body name="rshank" pos="0 0 -0.2">
          <joint name="rknee" type="hinge" axis="0 1 0" armature="0.004" range="-0.1 2.2" />
          <geom name="rshank" type="capsule" fromto="0 0 0 0 0 -0.17" size="0.01" mass="0.04" rgba="0.3 0.6 0.3 1" />
          <body name="rfoot" pos="0 0 -0.17">
            <joint name="rankle" type="hinge" axis="0 -1 0" armature="0.001" range="-0.8 0.8" />
            <geom name="rankle" type="capsule" fromto="0 0 0 0 0 -0.01" size="0.008" mass="0.005" rgba="0.3 0.6 0.3 1" />
            <geom name="rsole" class="foot" fromto="-0.03 0 -0.01 0.03 0 -0.01" mass="0.02" />
            <site name="rsole" pos="0.015 0 -0.01" size="0.07" />
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    
    <exclude body1="lshank" body2="rshank" />
    <exclude body1="lfoot" body2="rfoot" />
  </contact>

  <actuator>
    <motor name="lhip" joint="lhip" gear="1" ctrlrange="-3.71981466 3.71981466" />
    <motor name="lknee" joint="lknee" gear="2" ctrlrange="-2 2" />
    <motor name="rhip" joint="rhip" gear="1" ctrlrange="-3.71981466 3.71981466" />
    <motor name="rknee" joint="rknee" gear="2" ctrlrange="-2 2" />
    <motor name="lankle" joint="lankle" gear="1" ctrlrange="-4 4" />
    <motor name="rankle" joint="rankle" gear="1" ctrlrange="-4 4" />
  </actuator>

  <sensor>
    <touch name="lfoot" site="lsole" />
    <touch name="rfoot" site="rsole" />
  </sensor>
</mujoco>
