<!--
  Generated from scene6.xml and the 'vectored8' thruster layout by
  auv_mujoco.actuation.mjcf.thruster_scene_xml (docs/thrusters.md); edit the layout,
  not this file (MuJoCo writes 6 significant digits; the engine computes
  the gears at full precision). Each thruster: a site and a site actuator whose control is
  its force [N]; the engine writes the same elements from the vehicle's layout.
-->
<mujoco model="auv6_scene">
  <compiler angle="radian"/>

  <option timestep="0.001" integrator="RK4"/>

  <size nkey="1"/>

  <statistic extent="14" center="0 0 -1"/>

  <visual>
    <global azimuth="-120" elevation="-30" offwidth="1280" offheight="720"/>
    <quality shadowsize="0"/>
    <headlight ambient="0.35 0.4 0.45" specular="0.1 0.1 0.1"/>
    <map fogstart="2" fogend="8" znear="0.05" zfar="200"/>
    <rgba fog="0.05 0.25 0.35 1" haze="0.05 0.25 0.35 1"/>
  </visual>

  <default>
    <default class="auv6">
      <site size="0.03 0.005 0.005" group="4" rgba="1 0.3 0.1 1"/>
      <general ctrllimited="false"/>
    </default>
  </default>

  <asset>
    <texture type="skybox" colorspace="auto" name="water" builtin="gradient" rgb1="0.1 0.45 0.6" rgb2="0.01 0.08 0.15" width="64" height="384"/>
    <texture type="2d" colorspace="auto" name="sand" builtin="checker" rgb1="0.55 0.5 0.38" rgb2="0.5 0.45 0.34" width="128" height="128"/>
    <material name="hull" specular="0.3" shininess="0.4" rgba="0.95 0.75 0.1 1"/>
    <material name="fin" rgba="0.15 0.15 0.18 1"/>
    <material name="seabed" texture="sand" texrepeat="30 30"/>
    <material name="path" rgba="0.1 0.9 0.4 0.8"/>
    <material name="target" rgba="1 0.2 0.2 0.7"/>
  </asset>

  <worldbody>
    <geom name="seabed" size="40 40 0.1" pos="0 0 -4" type="plane" contype="0" conaffinity="0" material="seabed"/>
    <site name="reference_path" size="0.03 12.8062" pos="0 0 -0.3" quat="0.707107 0.552158 -0.441726 0" type="capsule" group="2" material="path"/>
    <camera name="overview" pos="0 0 30"/>
    <camera name="side" target="auv" pos="-6 -16 6" mode="targetbody"/>
    <light name="sun" castshadow="false" pos="0 0 30" diffuse="0.6 0.65 0.7" specular="0.1 0.1 0.1" type="directional"/>
    <body name="auv" childclass="auv6">
      <inertial pos="0 0 0" mass="185" diaginertia="5 50 50"/>
      <joint name="free" type="free" armature="30"/>
      <geom name="hull" size="0.75 0.25 0.25" type="ellipsoid" contype="0" conaffinity="0" group="1" fluidshape="ellipsoid" material="hull"/>
      <geom name="fin_top" size="0.09 0.01 0.14" pos="-0.66 0 0.2" type="box" contype="0" conaffinity="0" group="1" material="fin"/>
      <geom name="fin_bottom" size="0.09 0.01 0.14" pos="-0.66 0 -0.2" type="box" contype="0" conaffinity="0" group="1" material="fin"/>
      <geom name="fin_port" size="0.09 0.01 0.14" pos="-0.66 0.2 0" quat="0.707107 0.707107 0 0" type="box" contype="0" conaffinity="0" group="1" material="fin"/>
      <geom name="fin_starboard" size="0.09 0.01 0.14" pos="-0.66 -0.2 0" quat="0.707107 0.707107 0 0" type="box" contype="0" conaffinity="0" group="1" material="fin"/>
      <geom name="propeller" size="0.08 0.015" pos="-0.78 0 0" quat="0.707107 0 0.707107 0" type="cylinder" contype="0" conaffinity="0" group="1" material="fin"/>
      <site name="thruster"/>
      <site name="buoyancy" pos="0 0 0.05" rgba="0.2 0.5 1 1"/>
      <site name="imu"/>
      <site name="thruster_front_starboard" pos="0.5 -0.2 0" rgba="0.2 0.6 1 1"/>
      <site name="thruster_front_port" pos="0.5 0.2 0" rgba="0.2 0.6 1 1"/>
      <site name="thruster_rear_starboard" pos="-0.5 -0.2 0" rgba="0.2 0.6 1 1"/>
      <site name="thruster_rear_port" pos="-0.5 0.2 0" rgba="0.2 0.6 1 1"/>
      <site name="thruster_vertical_front_starboard" pos="0.4 -0.2 0" rgba="0.2 0.6 1 1"/>
      <site name="thruster_vertical_front_port" pos="0.4 0.2 0" rgba="0.2 0.6 1 1"/>
      <site name="thruster_vertical_rear_starboard" pos="-0.4 -0.2 0" rgba="0.2 0.6 1 1"/>
      <site name="thruster_vertical_rear_port" pos="-0.4 0.2 0" rgba="0.2 0.6 1 1"/>
      <camera name="chase" quat="0.791626 0.476321 -0.197299 -0.327902" pos="-4 -4 3" mode="trackcom"/>
      <camera name="astern" quat="0.528948 0.469269 -0.469269 -0.528948" pos="-5 0 0.6" mode="track"/>
    </body>
    <body name="target" mocap="true">
      <site name="target" size="0.12" group="2" material="target"/>
    </body>
  </worldbody>

  <actuator>
    <general name="surge" site="thruster"/>
    <general name="sway" site="thruster" gear="0 0.811321"/>
    <general name="heave" site="thruster" gear="0 0 0.811321"/>
    <general name="roll_moment" site="thruster" gear="0 0 0 1"/>
    <general name="pitch_moment" site="thruster" gear="0 0 0 0 1"/>
    <general name="yaw_moment" site="thruster" gear="0 0 0 0 0 1"/>
    <general name="thruster_front_starboard" site="thruster_front_starboard" ctrllimited="false" forcelimited="true" forcerange="-160 200" gear="0.707107 0.57369 0 0 0 0.0667082"/>
    <general name="thruster_front_port" site="thruster_front_port" ctrllimited="false" forcelimited="true" forcerange="-160 200" gear="0.707107 -0.57369 0 0 0 -0.0667082"/>
    <general name="thruster_rear_starboard" site="thruster_rear_starboard" ctrllimited="false" forcelimited="true" forcerange="-160 200" gear="0.707107 -0.57369 0 0 0 0.0667082"/>
    <general name="thruster_rear_port" site="thruster_rear_port" ctrllimited="false" forcelimited="true" forcerange="-160 200" gear="0.707107 0.57369 0 0 0 -0.0667082"/>
    <general name="thruster_vertical_front_starboard" site="thruster_vertical_front_starboard" ctrllimited="false" forcelimited="true" forcerange="-160 200" gear="0 0 0.811321 -0.0377358 -0.0754717"/>
    <general name="thruster_vertical_front_port" site="thruster_vertical_front_port" ctrllimited="false" forcelimited="true" forcerange="-160 200" gear="0 0 0.811321 0.0377358 -0.0754717"/>
    <general name="thruster_vertical_rear_starboard" site="thruster_vertical_rear_starboard" ctrllimited="false" forcelimited="true" forcerange="-160 200" gear="0 0 0.811321 -0.0377358 0.0754717"/>
    <general name="thruster_vertical_rear_port" site="thruster_vertical_rear_port" ctrllimited="false" forcelimited="true" forcerange="-160 200" gear="0 0 0.811321 0.0377358 0.0754717"/>
  </actuator>

  <sensor>
    <framepos objtype="site" objname="imu" name="position"/>
    <framequat objtype="site" objname="imu" name="attitude"/>
    <velocimeter site="imu" name="body_velocity"/>
    <gyro site="imu" name="body_angular_velocity"/>
  </sensor>

  <keyframe>
    <key name="home"/>
  </keyframe>
</mujoco>
