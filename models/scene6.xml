<!--
  Scene for the 6-DOF AUV: the vehicle (auv6.xml) in the water (world.xml: seabed, light,
  cameras, the paper's reference path and a mocap target marker).
-->
<mujoco model="auv6_scene">
  <include file="auv6.xml"/>
  <include file="world.xml"/>
</mujoco>
