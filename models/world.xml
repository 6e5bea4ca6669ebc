<!--
  The water both scenes share (scene.xml, scene6.xml): a seabed, one light, cameras,
  the paper's reference path and a mocap target marker. Lean for fast software
  rendering: one light, no shadows, no meshes, small textures. The look is underwater:
  a water-coloured background (the skybox) that the fog fades the seabed into, and a
  seabed of 1 m squares fixed to the earth, which stream past a tracking camera.
-->
<mujoco>
  <statistic center="0 0 -1" extent="14"/>

  <visual>
    <!-- Off-screen buffer sized for 1280x720 video. -->
    <global offwidth="1280" offheight="720" azimuth="-120" elevation="-30"/>
    <quality shadowsize="0"/>
    <headlight ambient="0.35 0.4 0.45" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>
    <!-- Fog from 21 m to 70 m (fogstart, fogend are in units of the extent, 14 m): the
         far seabed fades into the water; the overview camera, 30 m up, still sees the
         vehicle. The renderer turns fog on (a scene flag, off in MuJoCo by default). -->
    <map znear="0.05" zfar="200" fogstart="1.5" fogend="5"/>
    <rgba haze="0.06 0.28 0.38 1" fog="0.06 0.28 0.38 1"/>
  </visual>

  <asset>
    <!-- The water: lighter towards the surface, the fog's colour at the horizon. -->
    <texture name="water" type="skybox" builtin="gradient" rgb1="0.16 0.5 0.62"
             rgb2="0.06 0.28 0.38" width="32" height="32"/>
    <!-- Sand in 1 m squares (a checker texture is 2 x 2 squares; texuniform repeats
         it every 2 m of the plane), their edges marked. -->
    <texture name="sand" type="2d" builtin="checker" rgb1="0.56 0.51 0.39"
             rgb2="0.47 0.43 0.33" mark="edge" markrgb="0.66 0.62 0.5" width="64"
             height="64"/>
    <material name="seabed" texture="sand" texuniform="true" texrepeat="0.5 0.5"
              reflectance="0"/>
    <material name="path" rgba="0.1 0.9 0.4 0.8"/>
    <material name="target" rgba="1 0.2 0.2 0.7"/>
  </asset>

  <worldbody>
    <light name="sun" directional="true" castshadow="false" pos="0 0 30" dir="0 0 -1"
           diffuse="0.6 0.65 0.7" specular="0.1 0.1 0.1"/>
    <!-- The seabed, its top face at z = -4 m: a thin box rather than a plane, which
         MuJoCo draws as a fine grid of quads (ten times the draw cost on a software
         rasteriser, for the same picture under one directional light). -->
    <geom name="seabed" type="box" size="40 40 0.05" pos="0 0 -4.05" material="seabed"
          contype="0" conaffinity="0"/>
    <!-- The paper's path x_d = 8 sin(0.01 t), y_d = 10 sin(0.01 t): a segment. -->
    <site name="reference_path" type="capsule" fromto="-8 -10 -0.3 8 10 -0.3" size="0.03"
          material="path" group="2"/>
    <!-- Moving reference point: set data.mocap_pos to eta_d when rendering. -->
    <body name="target" mocap="true">
      <site name="target" type="sphere" size="0.12" material="target" group="2"/>
    </body>
    <camera name="overview" pos="0 0 30" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="side" mode="targetbody" target="auv" pos="-6 -16 6"/>
  </worldbody>
</mujoco>
