<!--
  Planar 5-link biped of Nakanishi et al. (paper Sec. II), modelled for mjxwalk.

  From the paper: each leg link 0.2 m; body 2.0 kg, thigh 0.64 kg, shank 0.05 kg (shank + sole);
  hips direct drive, knees through a 2.0 reduction; rounded soles, no ankles; foot switches; 1 kHz.
  Assumed here (not in the paper), chosen so the docs/design.md pattern walks in MuJoCo 3.17 at dt = 1 ms:
    - planar root: slide x (forward), slide z (up), hinge y (torso pitch); the tether boom is not modelled
    - torso COM on the hip axis; torso inertia of a 0.10 x 0.06 x 0.20 m box of 2.0 kg
    - sole: a sphere of radius 0.04 m centred at the shank tip; only soles collide, with the floor only;
      its foot switch (touch site) a sphere of 0.105 m, enclosing the largest sole a variant may have
    - armature 0.002 (hip) / 0.004 (knee) kg m^2, joint damping 0.01 N m s/rad, friction 1.0
    - hip torque limit 4 N m; knee motor limit 2 N m (gear 2, so 4 N m at the joint)
    - knee range -0.1 .. 2.2 rad (a mechanical stop against hyperextension)
  Conventions (see mjxwalk/biped.py): +x forward; hip flexion positive (thigh forward, axis -y);
  knee flexion positive (shank back, axis +y); torso pitch positive = leaning forward.
-->
<mujoco model="biped5">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81"/>
  <default>
    <joint damping="0.01"/>
    <geom contype="0" conaffinity="0" friction="1.0 0.005 0.0001" rgba="0.7 0.7 0.75 1"/>
    <default class="sole">
      <geom type="sphere" size="0.04" contype="1" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".85 .85 .85" rgb2=".7 .7 .7" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0"/>
  </asset>

  <worldbody>
    <light pos="0 -2 3" dir="0 1 -1" directional="true"/>
    <!-- priority 1: the floor's friction is the contact's (ground variants and friction sweeps set it) -->
    <geom name="floor" type="plane" size="50 2 0.1" material="grid" contype="1" conaffinity="1" condim="3" priority="1"/>
    <body name="torso" pos="0 0 0.44">
      <camera name="side" mode="trackcom" pos="0 -1.6 0.1" xyaxes="1 0 0 0 0 1"/>
      <joint name="rootx" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" damping="0" armature="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="2.0" diaginertia="0.00827 0.00827 0.00227"/>
      <geom name="torso" type="box" size="0.05 0.03 0.1" pos="0 0 0.1" mass="0" rgba="0.3 0.4 0.7 1"/>
      <site name="hip" pos="0 0 0" size="0.01"/>
      <!-- where a push acts: at the torso's centre of mass (variants.py moves it: push_z) -->
      <site name="push" pos="0 0 0" size="0.012"/>

      <body name="lthigh" pos="0 0.04 0">
        <joint name="lhip" type="hinge" axis="0 -1 0" armature="0.002"/>
        <geom name="lthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.8 0.3 0.3 1"/>
        <body name="lshank" pos="0 0 -0.2">
          <joint name="lknee" type="hinge" axis="0 1 0" armature="0.004" range="-0.1 2.2"/>
          <geom name="lshank" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.01" mass="0.04" rgba="0.8 0.3 0.3 1"/>
          <geom name="lsole" class="sole" pos="0 0 -0.2" mass="0.01"/>
          <site name="lsole" pos="0 0 -0.2" size="0.105"/>
        </body>
      </body>

      <body name="rthigh" pos="0 -0.04 0">
        <joint name="rhip" type="hinge" axis="0 -1 0" armature="0.002"/>
        <geom name="rthigh" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.015" mass="0.64" rgba="0.3 0.6 0.3 1"/>
        <body name="rshank" pos="0 0 -0.2">
          <joint name="rknee" type="hinge" axis="0 1 0" armature="0.004" range="-0.1 2.2"/>
          <geom name="rshank" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.01" mass="0.04" rgba="0.3 0.6 0.3 1"/>
          <geom name="rsole" class="sole" pos="0 0 -0.2" mass="0.01"/>
          <site name="rsole" pos="0 0 -0.2" size="0.105"/>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- only sole-floor pairs (docs/design.md): the soles, 0.08 m apart across the plane, would
         otherwise form a pair whose rows MJX carries (inactive) at every step -->
    <exclude body1="lshank" body2="rshank"/>
  </contact>

  <actuator>
    <motor name="lhip" joint="lhip" gear="1" ctrlrange="-4 4"/>
    <motor name="lknee" joint="lknee" gear="2" ctrlrange="-2 2"/>
    <motor name="rhip" joint="rhip" gear="1" ctrlrange="-4 4"/>
    <motor name="rknee" joint="rknee" gear="2" ctrlrange="-2 2"/>
  </actuator>

  <sensor>
    <touch name="lfoot" site="lsole"/>
    <touch name="rfoot" site="rsole"/>
  </sensor>
</mujoco>
