<!--
  The hull both vehicles share (auv.xml, planar; auv6.xml, free): a 1.5 m x 0.5 m
  ellipsoid torpedo with four fins and a propeller, visual only (no contacts). The
  geom "hull" is the shape MuJoCo's fluid model sees in hydrodynamics="fluid".
  Included inside the vehicle body; the includer defines materials "hull" and "fin".
-->
<mujoco>
  <geom name="hull" type="ellipsoid" size="0.75 0.25 0.25" fluidshape="ellipsoid"
        contype="0" conaffinity="0" group="1" material="hull"/>
  <geom name="fin_top" type="box" size="0.09 0.01 0.14" pos="-0.66 0 0.2"
        contype="0" conaffinity="0" group="1" material="fin"/>
  <geom name="fin_bottom" type="box" size="0.09 0.01 0.14" pos="-0.66 0 -0.2"
        contype="0" conaffinity="0" group="1" material="fin"/>
  <geom name="fin_port" type="box" size="0.09 0.01 0.14" pos="-0.66 0.2 0"
        euler="1.5707963 0 0" contype="0" conaffinity="0" group="1" material="fin"/>
  <geom name="fin_starboard" type="box" size="0.09 0.01 0.14" pos="-0.66 -0.2 0"
        euler="1.5707963 0 0" contype="0" conaffinity="0" group="1" material="fin"/>
  <geom name="propeller" type="cylinder" size="0.08 0.015" pos="-0.78 0 0"
        euler="0 1.5707963 0" contype="0" conaffinity="0" group="1" material="fin"/>
</mujoco>
