<!--
  Scene for the planar AUV: the vehicle (auv.xml) in the water (world.xml: seabed, light,
  cameras, the paper's reference path and a mocap target marker).
-->
<mujoco model="auv_scene">
  <include file="auv.xml"/>
  <include file="world.xml"/>
</mujoco>
