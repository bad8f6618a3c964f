<!--
  arm_joint.xml: one rigid link on a horizontal hinge under gravity, driven by a DC torque
  motor through a gearbox. The plant of the hosm MuJoCo scenarios with relative degree 2.

  Output and relative degree
    s = θ − θ_ref  (θ: joint "hinge", read by sensor "pos"; θ̇ by sensor "vel")
    s̈ = (gear·gain·ctrl − damping·θ̇ − frictionloss·sign θ̇ − m g l sin θ) / (I + armature)
    ctrl appears in s̈, so s has relative degree 2: z = (s, ṡ).

  What each parameter is physically (the scenario may override them per draw):
    joint damping      viscous friction of bearing + gearbox          [N·m·s/rad]
    joint frictionloss Coulomb (dry) friction torque of the gearbox    [N·m]
    joint armature     rotor inertia reflected through the gear (J_rotor·gear²) [kg·m²]
    link mass          point-mass-like rod, inertia from its geometry  [kg]
    motor ctrl         motor current                                    [A]
    motor gainprm[0]   motor torque constant k_t (the scenario's 'gain' multiplies it) [N·m/A]
    motor gear         gearbox ratio: joint torque = gear·k_t·ctrl = 1 N·m per A [-]

  Portable to MuJoCo 2.2.2 and 3.x: autolimits, no actearly/dampratio.
  Euler integration at 1 ms; the controller holds its output over the control period.
-->
<mujoco model="arm_joint">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" gravity="0 0 -9.81"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <default class="arm">
      <!-- The hinge: axis along y, so the link swings in the x–z plane under gravity. -->
      <joint type="hinge" axis="0 1 0" damping="0.02" frictionloss="0.05" armature="0.004"/>
      <geom type="capsule" size="0.02" rgba="0.85 0.45 0.15 1" density="0"/>
      <!-- DC motor as a <general> actuator without dynamics or bias (what <motor> is, but
           <motor> does not take gainprm in 2.2.2): ctrl is the motor current [A], gainprm the
           torque constant k_t [N·m/A], gear the gearbox ratio. Unlimited ctrl: the law's output
           is applied as is (its size is reported). -->
      <general dyntype="none" gaintype="fixed" biastype="none" gainprm="0.1" gear="10"/>
    </default>
    <default class="marker">
      <!-- Visual only: never collides. (A mocap body is welded to the world, its mass is unused.) -->
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.20 0.24 0.28" rgb2="0.16 0.19 0.22"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="6 6"/>  <!-- no reflectance: a mirror pass renders the scene twice -->
  </asset>

  <worldbody>
    <light name="key" pos="0.4 -1.2 1.6" dir="-0.2 0.6 -0.8" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="1.5 1.5 0.05" pos="0 0 -0.6" material="grid"
          contype="0" conaffinity="0"/>
    <!-- Fixed camera framing the support, the link's whole circle and the reference marker. -->
    <camera name="front" mode="fixed" pos="0 -1.9 0.05" xyaxes="1 0 0 0 0 1"/>
    <!-- Support post and bearing housing. -->
    <geom name="post" type="box" size="0.03 0.03 0.32" pos="0 0.06 -0.30" rgba="0.5 0.5 0.55 1"
          contype="0" conaffinity="0"/>
    <geom name="housing" type="cylinder" size="0.05 0.03" pos="0 0.03 0" euler="1.5708 0 0"
          rgba="0.3 0.3 0.35 1" contype="0" conaffinity="0"/>

    <body name="link" childclass="arm">
      <joint name="hinge"/>
      <!-- θ = 0: hanging straight down. The rod is 0.4 m long, 1 kg, COM at 0.2 m. -->
      <geom name="rod" fromto="0 0 0 0 0 -0.4" mass="1.0"/>
      <geom name="tip" type="sphere" size="0.035" pos="0 0 -0.4" mass="0" rgba="0.9 0.2 0.1 1"/>
      <site name="tip" pos="0 0 -0.4" size="0.01"/>
    </body>

    <!-- The reference θ_ref: a translucent ghost link, a mocap body the program rotates. -->
    <body name="reference" mocap="true">
      <geom class="marker" type="capsule" fromto="0 -0.01 0 0 -0.01 -0.4" size="0.012"
            rgba="0.2 0.8 0.3 0.45"/>
      <geom class="marker" type="sphere" pos="0 -0.01 -0.4" size="0.03" rgba="0.2 0.8 0.3 0.6"/>
    </body>
  </worldbody>

  <actuator>
    <general name="motor" class="arm" joint="hinge"/>
  </actuator>

  <sensor>
    <!-- z_1 = pos − θ_ref, z_2 = vel. -->
    <jointpos name="pos" joint="hinge"/>
    <jointvel name="vel" joint="hinge"/>
  </sensor>
</mujoco>
