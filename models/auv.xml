<!--
  Planar torpedo AUV carrying the paper's Table 1 (see README.md for every number).

  Degrees of freedom: slide "x", slide "y" (earth frame) and hinge "yaw" (earth z), so
  qpos = eta = (x, y, psi) and qvel = (x_dot, y_dot, r); nu = R(psi)^T qvel.
  Values below are those of hydrodynamics="table1" for the default AUVParams; the
  MuJoCo engine rewrites them from the parameters it is given (auv_mujoco.mujoco).
-->
<mujoco model="auv">
  <compiler angle="radian" autolimits="true"/>

  <!-- Gravity off (planar, neutrally buoyant). density/viscosity 0: MuJoCo's fluid
       model is off in table1 mode; hydrodynamics="fluid" sets 1000 / 0.0009. -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 0" density="0" viscosity="0"/>

  <default>
    <default class="auv">
      <!-- armature = isotropic added mass min(-X_udot, -Y_vdot) = 30 kg;
           damping = isotropic share of the (gear-scaled) linear damping = 70 kg/s. -->
      <joint type="slide" armature="30" damping="70"/>
      <site group="4" size="0.03" rgba="1 0.3 0.1 1"/>
      <motor ctrllimited="false"/>
    </default>
  </default>

  <asset>
    <material name="hull" rgba="0.95 0.75 0.1 1" specular="0.3" shininess="0.4"/>
    <material name="fin" rgba="0.15 0.15 0.18 1"/>
  </asset>

  <worldbody>
    <body name="auv" childclass="auv">
      <!-- m = 185 kg, I_z = 50 kg m^2 (Table 1); I_x, I_y of a slender hull of
           revolution (unused by the planar joints, I_y = I_z). -->
      <inertial pos="0 0 0" mass="185" diaginertia="5 50 50"/>
      <joint name="x" axis="1 0 0"/>
      <joint name="y" axis="0 1 0"/>
      <!-- yaw: armature = -N_rdot = 30, damping = -N_r = 50 (linear), -N_|r|r = 100 (r|r|) -->
      <joint name="yaw" type="hinge" axis="0 0 1" armature="30" damping="50 100"/>
      <include file="hull.xml"/>
      <!-- Body-frame thrusters act at the centre of mass; imu carries the sensors. -->
      <site name="thruster" pos="0 0 0"/>
      <site name="imu" pos="0 0 0"/>
      <camera name="chase" mode="trackcom" pos="-4 -4 3" xyaxes="0.7071 -0.7071 0 0.331 0.331 0.883"/>
    </body>
  </worldbody>

  <!-- Body-frame surge force X, sway force Y [N], yaw moment N [N m] via site gear.
       Sway gear = m_u / m_v = 215 / 265: MuJoCo's translational inertia is isotropic
       (m - X_udot = 215 kg), the gear supplies the extra sway added mass (README). -->
  <actuator>
    <motor name="surge" class="auv" site="thruster" gear="1 0 0 0 0 0"/>
    <motor name="sway" class="auv" site="thruster" gear="0 0.8113207547169812 0 0 0 0"/>
    <motor name="yaw_moment" class="auv" site="thruster" gear="0 0 0 0 0 1"/>
  </actuator>

  <sensor>
    <jointpos name="pose_x" joint="x"/>
    <jointpos name="pose_y" joint="y"/>
    <jointpos name="pose_yaw" joint="yaw"/>
    <velocimeter name="body_velocity" site="imu"/>
    <gyro name="body_angular_velocity" site="imu"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0" qvel="0 0 0"/>
  </keyframe>
</mujoco>
