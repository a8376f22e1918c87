<!-- ocpbench's quadruped "ant" (written for ocpbench, after the layout of the MuJoCo/Gym ant):
     a spherical torso on a free joint, four two-segment legs (hip hinge about the vertical, ankle
     hinge about the horizontal axis across the leg), eight torque motors (gear 60, |u| <= 1),
     a ground plane. SI units; timestep 0.01 s. -->
<mujoco model="ocpbench_ant">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="Euler"/>
  <default>
    <joint limited="true" damping="1" armature="0.01"/>
    <geom condim="3" friction="1 0.5 0.5" density="500" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="60"/>
  </default>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="20 20 0.1" rgba="0.9 0.9 0.9 1"/>
    <body name="torso" pos="0 0 0.45">
      <freejoint name="root"/>
      <geom name="torso_geom" type="sphere" size="0.2" mass="2.0"/>
      <body name="leg1" pos="0.14 0.14 0">
        <joint name="hip1" type="hinge" axis="0 0 1" range="-35 35"/>
        <geom type="capsule" fromto="0 0 0 0.14 0.14 0" size="0.06"/>
        <body name="foot1" pos="0.14 0.14 0">
          <joint name="ankle1" type="hinge" axis="-1 1 0" range="-30 60"/>
          <geom type="capsule" fromto="0 0 0 0.2 0.2 -0.28" size="0.06"/>
        </body>
      </body>
      <body name="leg2" pos="-0.14 0.14 0">
        <joint name="hip2" type="hinge" axis="0 0 1" range="-35 35"/>
        <geom type="capsule" fromto="0 0 0 -0.14 0.14 0" size="0.06"/>
        <body name="foot2" pos="-0.14 0.14 0">
          <joint name="ankle2" type="hinge" axis="-1 -1 0" range="-30 60"/>
          <geom type="capsule" fromto="0 0 0 -0.2 0.2 -0.28" size="0.06"/>
        </body>
      </body>
      <body name="leg3" pos="-0.14 -0.14 0">
        <joint name="hip3" type="hinge" axis="0 0 1" range="-35 35"/>
        <geom type="capsule" fromto="0 0 0 -0.14 -0.14 0" size="0.06"/>
        <body name="foot3" pos="-0.14 -0.14 0">
          <joint name="ankle3" type="hinge" axis="1 -1 0" range="-30 60"/>
          <geom type="capsule" fromto="0 0 0 -0.2 -0.2 -0.28" size="0.06"/>
        </body>
      </body>
      <body name="leg4" pos="0.14 -0.14 0">
        <joint name="hip4" type="hinge" axis="0 0 1" range="-35 35"/>
        <geom type="capsule" fromto="0 0 0 0.14 -0.14 0" size="0.06"/>
        <body name="foot4" pos="0.14 -0.14 0">
          <joint name="ankle4" type="hinge" axis="1 1 0" range="-30 60"/>
          <geom type="capsule" fromto="0 0 0 0.2 -0.2 -0.28" size="0.06"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="hip1"/> <motor joint="ankle1"/>
    <motor joint="hip2"/> <motor joint="ankle2"/>
    <motor joint="hip3"/> <motor joint="ankle3"/>
    <motor joint="hip4"/> <motor joint="ankle4"/>
  </actuator>
</mujoco>
