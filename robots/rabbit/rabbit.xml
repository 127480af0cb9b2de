<!-- RABBIT (Chevallereau et al., "RABBIT: a testbed for advanced control theory", IEEE Control Systems
  Magazine 23(5), 2003; the same table in Westervelt, Grizzle & Koditschek, "Hybrid zero dynamics of planar
  biped walkers", IEEE TAC 48(1), 2003, Table I): a planar 5-link biped with point feet on a boom.
  As published: torso 12 kg, 0.625 m, 1.33 kg m^2 about its centre of mass 0.24 m above the hip; femur
  6.8 kg, 0.4 m, 0.47 kg m^2, centre of mass 0.11 m below the hip; tibia 3.2 kg, 0.4 m, 0.20 kg m^2,
  centre of mass 0.24 m below the knee; rotor inertia 3.32e-4 kg m^2 behind a 50:1 gear (an armature of
  3.32e-4 * 50^2 = 0.83 kg m^2 at each joint).
  mjxwalk's choices, not the table's: the point feet are spheres of 2 cm radius (MuJoCo needs a
  geometry to touch the floor); the legs' inertias about their own axes (iyy is the only one a planar
  model uses; ixx, izz are set for a valid body); the joint limits; the torque limit, 150 N m at each
  joint (robots/rabbit/card.toml); the floor's contact is MuJoCo's default. The boom is the planar root
  (rootx, rootz, rooty). -->
<mujoco model="rabbit">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" gravity="0 0 -9.81" />
  <default>
    <joint damping="0" />
    <geom contype="0" conaffinity="0" friction="1.0 0.005 0.0001" rgba="0.7 0.7 0.75 1" />
    <default class="sole">
      <geom type="sphere" size="0.02" contype="1" conaffinity="1" condim="3" rgba="0.2 0.2 0.2 1" />
    </default>
  </default>
  <worldbody>
    <light pos="0 -2 3" dir="0 1 -1" directional="true" />
    <geom name="floor" type="plane" size="50 2 0.1" contype="1" conaffinity="1" condim="3" />
    <body name="torso" pos="0 0 0.82">
      <joint name="rootx" type="slide" axis="1 0 0" />
      <joint name="rootz" type="slide" axis="0 0 1" />
      <joint name="rooty" type="hinge" axis="0 1 0" />
      <inertial pos="0 0 0.24" mass="12.0" diaginertia="1.33 1.33 0.1" />
      <geom name="torso" type="capsule" fromto="0 0 0 0 0 0.625" size="0.04" mass="0" />
      <site name="push" pos="0 0 0.24" size="0.02" />
      <body name="lthigh" pos="0 0.06 0">
        <joint name="lhip" type="hinge" axis="0 -1 0" armature="0.83" />
        <inertial pos="0 0 -0.11" mass="6.8" diaginertia="0.47 0.47 0.05" />
        <geom name="lthigh" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.03" mass="0" rgba="0.8 0.3 0.3 1" />
        <body name="lshank" pos="0 0 -0.4">
          <joint name="lknee" type="hinge" axis="0 1 0" armature="0.83" range="-0.1 2.2" />
          <inertial pos="0 0 -0.24" mass="3.2" diaginertia="0.2 0.2 0.02" />
          <geom name="lshank" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02" mass="0" rgba="0.8 0.3 0.3 1" />
          <geom name="lsole" class="sole" pos="0 0 -0.4" mass="0" />
          <site name="lsole" pos="0 0 -0.4" size="0.04" />
        </body>
      </body>
      <body name="rthigh" pos="0 -0.06 0">
        <joint name="rhip" type="hinge" axis="0 -1 0" armature="0.83" />
        <inertial pos="0 0 -0.11" mass="6.8" diaginertia="0.47 0.47 0.05" />
        <geom name="rthigh" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.03" mass="0" rgba="0.3 0.6 0.3 1" />
        <body name="rshank" pos="0 0 -0.4">
          <joint name="rknee" type="hinge" axis="0 1 0" armature="0.83" range="-0.1 2.2" />
          <inertial pos="0 0 -0.24" mass="3.2" diaginertia="0.2 0.2 0.02" />
          <geom name="rshank" type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02" mass="0" rgba="0.3 0.6 0.3 1" />
          <geom name="rsole" class="sole" pos="0 0 -0.4" mass="0" />
          <site name="rsole" pos="0 0 -0.4" size="0.04" />
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="lhip" joint="lhip" gear="1" ctrlrange="-150 150" />
    <motor name="lknee" joint="lknee" gear="1" ctrlrange="-150 150" />
    <motor name="rhip" joint="rhip" gear="1" ctrlrange="-150 150" />
    <motor name="rknee" joint="rknee" gear="1" ctrlrange="-150 150" />
  </actuator>
  <sensor>
    <touch name="lfoot" site="lsole" />
    <touch name="rfoot" site="rsole" />
  </sensor>
</mujoco>
