<!--
  The same torpedo AUV free in six degrees of freedom (see README.md for every number).

  One free joint "free": qpos = (x, y, z, quaternion w x y z), earth frame, z up;
  qvel = (earth-frame velocity of the centre of gravity, body-frame angular velocity).
  The body origin is the centre of gravity; site "buoyancy" marks the centre of
  buoyancy (metacentric height BG above it). Six motors apply the body-frame
  generalised forces tau = (X, Y, Z, K, M, N): forces on the thrust line through site
  "thruster", moments about the centre of gravity. Values below are those of
  hydrodynamics="table1" for the default AUVParams; the MuJoCo engine rewrites them
  from the parameters it is given (auv_mujoco.mujoco.vehicle6).
-->
<mujoco model="auv6">
  <compiler angle="radian" autolimits="true"/>

  <!-- Gravity on: the weight is MuJoCo's own; the buoyancy B = W acts at the centre
       of buoyancy through the passive forces. density/viscosity 0: the fluid model
       is off in table1 mode; hydrodynamics="fluid" sets 1000 / 0.0009. -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81" density="0" viscosity="0"/>

  <default>
    <default class="auv6">
      <site group="4" size="0.03" rgba="1 0.3 0.1 1"/>
      <motor ctrllimited="false"/>
    </default>
  </default>

  <asset>
    <material name="hull" rgba="0.95 0.75 0.1 1" specular="0.3" shininess="0.4"/>
    <material name="fin" rgba="0.15 0.15 0.18 1"/>
  </asset>

  <worldbody>
    <body name="auv" childclass="auv6">
      <!-- m = 185 kg, I_z = 50 kg m^2 (Table 1); I_x = 5, I_y = I_z (hull of revolution). -->
      <inertial pos="0 0 0" mass="185" diaginertia="5 50 50"/>
      <!-- armature: isotropic added mass min(-X_udot, -Y_vdot, -Z_wdot) = 30 kg on the
           translations, -K_pdot, -M_qdot, -N_rdot on the rotations. MJCF gives a free
           joint one armature for all six dofs: 30 here, which is also -M_qdot and
           -N_rdot; the engine writes roll's -K_pdot = 0.5 kg m^2 per dof (a plain
           mj_step of this file has 30 on roll). -->
      <joint name="free" type="free" armature="30" damping="0"/>
      <include file="hull.xml"/>
      <site name="thruster" pos="0 0 0"/>
      <site name="buoyancy" pos="0 0 0.05" rgba="0.2 0.5 1 1"/>
      <site name="imu" pos="0 0 0"/>
      <camera name="chase" mode="trackcom" pos="-4 -4 3" xyaxes="0.7071 -0.7071 0 0.331 0.331 0.883"/>
      <camera name="astern" mode="track" pos="-5 0 0.6" xyaxes="0 -1 0 0.12 0 1"/>
    </body>
  </worldbody>

  <!-- Body-frame forces X, Y, Z [N] on the thrust line, moments K, M, N [N m]. The
       force gears s_i = m_ref / m_i supply the anisotropic added mass (MuJoCo's
       translational inertia is isotropic); the engine sets them and, for a thrust
       line off the centre of gravity, the torque that keeps r x F unscaled. -->
  <actuator>
    <motor name="surge" site="thruster" gear="1 0 0 0 0 0"/>
    <motor name="sway" site="thruster" gear="0 0.8113207547169812 0 0 0 0"/>
    <motor name="heave" site="thruster" gear="0 0 0.8113207547169812 0 0 0"/>
    <motor name="roll_moment" site="thruster" gear="0 0 0 1 0 0"/>
    <motor name="pitch_moment" site="thruster" gear="0 0 0 0 1 0"/>
    <motor name="yaw_moment" site="thruster" gear="0 0 0 0 0 1"/>
  </actuator>

  <sensor>
    <framepos name="position" objtype="site" objname="imu"/>
    <framequat name="attitude" objtype="site" objname="imu"/>
    <velocimeter name="body_velocity" site="imu"/>
    <gyro name="body_angular_velocity" site="imu"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0" qvel="0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
