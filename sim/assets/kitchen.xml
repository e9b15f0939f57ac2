<!-- uvd kitchen: a counter with seven manipulable parts mirroring FrankaKitchen, built only from
     MuJoCo primitives, and a gantry robot with a two-finger gripper.
     Frame: x to the right, y away from the camera, z up; the counter top is z = 0.
     Names used by the C++ side (sim/kitchen_model.cpp): joints robot_x/y/z, finger_l/r,
     microwave, hinge_cabinet, slide_cabinet, light_switch, knob_bottom, knob_top, kettle;
     sites ee, *_handle, kettle_target; materials lamp_bulb, burner_bottom, burner_top;
     camera front; equalities grasp_* (inactive until the gripper closes). -->
<mujoco model="uvd_kitchen">
  <compiler angle="radian" autolimits="true"/>
  <!-- 40 physics steps of 1/600 s per 15 Hz control step. -->
  <option timestep="0.0016666666666666668" integrator="implicit" cone="elliptic"/>
  <size njmax="2000" nconmax="400"/>
  <visual>
    <global offwidth="224" offheight="224"/>
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="0.25 0.25 0.25" diffuse="0.45 0.45 0.45" specular="0.05 0.05 0.05"/>
  </visual>

  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.42 0.40 0.38"
             rgb2="0.36 0.34 0.32" width="64" height="64"/>
    <texture name="wall_tex" type="2d" builtin="flat" rgb1="0.78 0.80 0.82" width="8" height="8"/>
    <material name="floor" texture="floor_tex" texrepeat="6 6"/>
    <material name="wall" texture="wall_tex" rgba="0.80 0.82 0.85 1"/>
    <material name="counter" rgba="0.55 0.42 0.30 1"/>
    <material name="steel" rgba="0.55 0.57 0.60 1" specular="0.4"/>
    <material name="dark" rgba="0.12 0.12 0.14 1"/>
    <material name="white" rgba="0.92 0.92 0.90 1"/>
    <material name="glass" rgba="0.10 0.14 0.18 1" specular="0.6"/>
    <material name="microwave_inside" rgba="1.0 0.85 0.25 1" emission="0.6"/>
    <material name="slide_inside" rgba="0.25 0.55 1.0 1" emission="0.3"/>
    <material name="hinge_inside" rgba="0.20 0.85 0.35 1" emission="0.3"/>
    <material name="handle" rgba="0.15 0.15 0.15 1" specular="0.5"/>
    <material name="robot" rgba="0.95 0.45 0.10 1"/>
    <material name="robot_dark" rgba="0.25 0.25 0.28 1"/>
    <material name="kettle" rgba="0.75 0.10 0.12 1" specular="0.5"/>
    <material name="knob" rgba="0.95 0.95 0.95 1"/>
    <material name="switch" rgba="0.95 0.95 0.95 1"/>
    <material name="pad" rgba="0.15 0.45 0.85 1"/>
    <!-- Driven from code at render time: off = dark, on = emissive. -->
    <material name="lamp_bulb" rgba="0.30 0.30 0.28 1"/>
    <material name="burner_bottom" rgba="0.18 0.18 0.18 1"/>
    <material name="burner_top" rgba="0.18 0.18 0.18 1"/>
  </asset>

  <default>
    <geom contype="1" conaffinity="1" friction="0.8 0.01 0.001" solref="0.01 1"/>
    <!-- The robot never touches the kitchen: it manipulates through its grasp constraints. -->
    <default class="robot">
      <geom contype="0" conaffinity="0" material="robot"/>
    </default>
    <default class="fixture">
      <geom contype="0" conaffinity="0"/>
    </default>
    <default class="handle">
      <geom contype="0" conaffinity="0" material="handle"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0.3 -0.8 2.2" dir="-0.1 0.4 -1" directional="true" castshadow="false"
           diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <camera name="front" pos="0 -1.32 1.02" xyaxes="1 0 0 0 0.387 0.922" fovy="52"/>

    <geom name="floor" type="plane" pos="0 0 -0.9" size="3 3 0.1" material="floor"/>
    <geom name="counter" type="box" pos="0 0.1 -0.45" size="0.85 0.45 0.45" material="counter"/>
    <geom name="wall" type="box" pos="0 0.57 0.4" size="1.0 0.02 1.3" material="wall"/>

    <!-- Gantry: two rails, a bridge moving in y, a carriage moving in x, a column moving in z. -->
    <geom class="robot" name="rail_l" type="box" pos="-0.82 0.08 1.12" size="0.02 0.45 0.02"
          material="robot_dark"/>
    <geom class="robot" name="rail_r" type="box" pos="0.82 0.08 1.12" size="0.02 0.45 0.02"
          material="robot_dark"/>
    <geom class="robot" name="post_l" type="box" pos="-0.82 0.53 0.55" size="0.02 0.02 0.57"
          material="robot_dark"/>
    <geom class="robot" name="post_r" type="box" pos="0.82 0.53 0.55" size="0.02 0.02 0.57"
          material="robot_dark"/>
    <body name="bridge" pos="0 0 1.16">
      <joint name="robot_y" type="slide" axis="0 1 0" range="-0.35 0.53" damping="400"
             armature="2"/>
      <inertial pos="0 0 0" mass="3" diaginertia="0.5 0.01 0.5"/>
      <geom class="robot" type="box" size="0.84 0.025 0.02"/>
      <body name="carriage" pos="0 0 0">
        <joint name="robot_x" type="slide" axis="1 0 0" range="-0.72 0.72" damping="250"
               armature="1"/>
        <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
        <geom class="robot" type="box" size="0.05 0.05 0.035" material="robot_dark"/>
        <body name="column" pos="0 0 -0.16">
          <joint name="robot_z" type="slide" axis="0 0 1" range="-0.95 -0.05" damping="250"
                 armature="1"/>
          <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
          <geom class="robot" type="box" pos="0 0 0.62" size="0.01 0.01 0.6" material="robot_dark"/>
          <geom class="robot" type="box" pos="0 0 0.02" size="0.035 0.025 0.018"/>
          <site name="ee" pos="0 0 -0.05" size="0.008" rgba="0 1 0 0"/>
          <body name="finger_l_body" pos="-0.03 0 -0.04">
            <joint name="finger_l" type="slide" axis="1 0 0" range="0 0.022" damping="5"/>
            <inertial pos="0 0 0" mass="0.05" diaginertia="1e-4 1e-4 1e-4"/>
            <geom class="robot" type="box" size="0.006 0.012 0.03" material="robot_dark"/>
          </body>
          <body name="finger_r_body" pos="0.03 0 -0.04">
            <joint name="finger_r" type="slide" axis="-1 0 0" range="0 0.022" damping="5"/>
            <inertial pos="0 0 0" mass="0.05" diaginertia="1e-4 1e-4 1e-4"/>
            <geom class="robot" type="box" size="0.006 0.012 0.03" material="robot_dark"/>
          </body>
        </body>
      </body>
    </body>

    <!-- Microwave on the left of the counter: hinge on its left edge, opens towards the camera. -->
    <body name="microwave_body" pos="-0.5 0.3 0">
      <geom class="fixture" type="box" pos="0 0.14 0.12" size="0.16 0.01 0.12" material="white"/>
      <geom class="fixture" type="box" pos="0 0 0.235" size="0.16 0.15 0.008" material="white"/>
      <geom type="box" pos="0 0 0.008" size="0.16 0.15 0.008" material="white"/>
      <geom class="fixture" type="box" pos="-0.152 0 0.12" size="0.008 0.15 0.12" material="white"/>
      <geom class="fixture" type="box" pos="0.152 0 0.12" size="0.008 0.15 0.12" material="white"/>
      <geom class="fixture" type="box" pos="0 0.12 0.12" size="0.14 0.005 0.1"
            material="microwave_inside"/>
      <geom class="fixture" type="box" pos="0 0 0.018" size="0.14 0.13 0.003"
            material="microwave_inside"/>
      <body name="microwave_door" pos="-0.16 -0.155 0.12">
        <joint name="microwave" type="hinge" axis="0 0 1" range="-1.6 0" damping="1.5"
               frictionloss="0.05" armature="0.01"/>
        <geom class="fixture" type="box" pos="0.16 -0.008 0" size="0.16 0.008 0.12"
              material="white" mass="0.4"/>
        <geom class="fixture" type="box" pos="0.14 -0.017 0" size="0.11 0.002 0.08"
              material="glass" mass="0.05"/>
        <geom class="handle" type="box" pos="0.29 -0.05 0" size="0.01 0.01 0.08" mass="0.02"/>
        <geom class="handle" type="box" pos="0.29 -0.03 0.07" size="0.006 0.02 0.006" mass="0.01"/>
        <geom class="handle" type="box" pos="0.29 -0.03 -0.07" size="0.006 0.02 0.006" mass="0.01"/>
        <site name="microwave_handle" pos="0.29 -0.05 0" size="0.01" rgba="1 0 0 0"/>
      </body>
    </body>

    <!-- Stove in the middle: two burners on top, their knobs on the front face. -->
    <body name="stove" pos="0 0.28 0">
      <geom type="box" pos="0 0 0.06" size="0.2 0.17 0.06" material="steel"/>
      <geom name="burner_bottom_geom" class="fixture" type="cylinder" pos="-0.1 0 0.121"
            size="0.08 0.002" material="burner_bottom"/>
      <geom name="burner_top_geom" class="fixture" type="cylinder" pos="0.1 0 0.121"
            size="0.08 0.002" material="burner_top"/>
      <geom class="fixture" type="cylinder" pos="-0.1 0 0.124" size="0.03 0.002" material="dark"/>
      <geom class="fixture" type="cylinder" pos="0.1 0 0.124" size="0.03 0.002" material="dark"/>
      <body name="knob_bottom_body" pos="-0.1 -0.17 0.06">
        <joint name="knob_bottom" type="hinge" axis="0 1 0" range="0 1.6" damping="0.02"
               frictionloss="0.03" armature="0.001"/>
        <geom class="fixture" type="cylinder" pos="0 -0.008 0" euler="1.5708 0 0"
              size="0.025 0.008" material="knob" mass="0.02"/>
        <geom class="handle" type="box" pos="0 -0.02 0.025" size="0.006 0.006 0.03" mass="0.01"/>
        <site name="knob_bottom_handle" pos="0 -0.026 0.045" size="0.01" rgba="1 0 0 0"/>
      </body>
      <body name="knob_top_body" pos="0.1 -0.17 0.06">
        <joint name="knob_top" type="hinge" axis="0 1 0" range="0 1.6" damping="0.02"
               frictionloss="0.03" armature="0.001"/>
        <geom class="fixture" type="cylinder" pos="0 -0.008 0" euler="1.5708 0 0"
              size="0.025 0.008" material="knob" mass="0.02"/>
        <geom class="handle" type="box" pos="0 -0.02 0.025" size="0.006 0.006 0.03" mass="0.01"/>
        <site name="knob_top_handle" pos="0 -0.026 0.045" size="0.01" rgba="1 0 0 0"/>
      </body>
    </body>

    <!-- Kettle on the counter in front of the stove; it goes to the blue pad on the right. -->
    <geom name="kettle_pad" class="fixture" type="cylinder" pos="0.42 -0.05 0.001"
          size="0.08 0.001" material="pad"/>
    <site name="kettle_target" pos="0.42 -0.05 0" size="0.01" rgba="0 0 1 0"/>
    <body name="kettle_body" pos="-0.2 -0.06 0.001">
      <freejoint name="kettle"/>
      <geom type="cylinder" pos="0 0 0.06" size="0.06 0.06" material="kettle" mass="0.4"/>
      <geom class="fixture" type="cylinder" pos="0 0 0.125" size="0.035 0.006" material="kettle"
            mass="0.02"/>
      <geom class="fixture" type="capsule" fromto="0.05 0 0.08 0.1 0 0.11" size="0.01"
            material="kettle" mass="0.01"/>
      <geom class="handle" type="box" pos="0 0 0.175" size="0.04 0.008 0.008" mass="0.01"/>
      <geom class="handle" type="box" pos="-0.035 0 0.15" size="0.006 0.006 0.025" mass="0.005"/>
      <geom class="handle" type="box" pos="0.035 0 0.15" size="0.006 0.006 0.025" mass="0.005"/>
      <site name="kettle_handle" pos="0 0 0.175" size="0.01" rgba="1 0 0 0"/>
    </body>

    <!-- Light switch on the wall right of the stove; the lamp hangs above the stove. -->
    <geom class="fixture" type="box" pos="0.42 0.548 0.3" size="0.05 0.004 0.07" material="white"/>
    <body name="light_switch_body" pos="0.42 0.54 0.3">
      <joint name="light_switch" type="hinge" axis="0 -1 0" range="0 1.2" damping="0.02"
             frictionloss="0.03" armature="0.001"/>
      <geom class="fixture" type="cylinder" euler="1.5708 0 0" size="0.018 0.01" material="dark"
            mass="0.01"/>
      <geom class="handle" type="box" pos="0 -0.02 0.03" size="0.007 0.007 0.035" material="switch"
            mass="0.01"/>
      <site name="light_switch_handle" pos="0 -0.028 0.055" size="0.01" rgba="1 0 0 0"/>
    </body>
    <geom class="fixture" type="box" pos="0 0.5 0.72" size="0.12 0.07 0.02" material="dark"/>
    <geom name="lamp_bulb_geom" class="fixture" type="box" pos="0 0.46 0.695"
          size="0.11 0.04 0.012" material="lamp_bulb"/>

    <!-- Upper cabinets on the wall: sliding door on the left, hinged door on the right. -->
    <body name="slide_cabinet_body" pos="-0.45 0.45 0.7">
      <geom class="fixture" type="box" pos="0 0.1 0" size="0.26 0.01 0.15" material="white"/>
      <geom class="fixture" type="box" pos="0 0 0.145" size="0.26 0.11 0.008" material="white"/>
      <geom class="fixture" type="box" pos="0 0 -0.145" size="0.26 0.11 0.008" material="white"/>
      <geom class="fixture" type="box" pos="-0.255 0 0" size="0.008 0.11 0.15" material="white"/>
      <geom class="fixture" type="box" pos="0.255 0 0" size="0.008 0.11 0.15" material="white"/>
      <geom class="fixture" type="box" pos="0 0.085 0" size="0.24 0.005 0.13"
            material="slide_inside"/>
      <geom class="fixture" type="box" pos="0.125 -0.115 0" size="0.125 0.006 0.14"
            material="white"/>
      <body name="slide_door" pos="-0.125 -0.13 0">
        <joint name="slide_cabinet" type="slide" axis="1 0 0" range="0 0.26" damping="4"
               frictionloss="0.3" armature="0.05"/>
        <geom class="fixture" type="box" size="0.125 0.006 0.14" material="white" mass="0.3"/>
        <geom class="handle" type="box" pos="-0.08 -0.035 0" size="0.01 0.01 0.06" mass="0.02"/>
        <geom class="handle" type="box" pos="-0.08 -0.02 0.05" size="0.006 0.015 0.006" mass="0.01"/>
        <geom class="handle" type="box" pos="-0.08 -0.02 -0.05" size="0.006 0.015 0.006"
              mass="0.01"/>
        <site name="slide_cabinet_handle" pos="-0.08 -0.035 0" size="0.01" rgba="1 0 0 0"/>
      </body>
    </body>
    <body name="hinge_cabinet_body" pos="0.45 0.45 0.7">
      <geom class="fixture" type="box" pos="0 0.1 0" size="0.22 0.01 0.15" material="white"/>
      <geom class="fixture" type="box" pos="0 0 0.145" size="0.22 0.11 0.008" material="white"/>
      <geom class="fixture" type="box" pos="0 0 -0.145" size="0.22 0.11 0.008" material="white"/>
      <geom class="fixture" type="box" pos="-0.215 0 0" size="0.008 0.11 0.15" material="white"/>
      <geom class="fixture" type="box" pos="0.215 0 0" size="0.008 0.11 0.15" material="white"/>
      <geom class="fixture" type="box" pos="0 0.085 0" size="0.2 0.005 0.13"
            material="hinge_inside"/>
      <body name="hinge_door" pos="0.22 -0.115 0">
        <joint name="hinge_cabinet" type="hinge" axis="0 0 1" range="0 1.6" damping="1.5"
               frictionloss="0.05" armature="0.01"/>
        <geom class="fixture" type="box" pos="-0.22 -0.008 0" size="0.22 0.008 0.15"
              material="white" mass="0.4"/>
        <geom class="handle" type="box" pos="-0.38 -0.045 0" size="0.01 0.01 0.07" mass="0.02"/>
        <geom class="handle" type="box" pos="-0.38 -0.03 0.06" size="0.006 0.015 0.006"
              mass="0.01"/>
        <geom class="handle" type="box" pos="-0.38 -0.03 -0.06" size="0.006 0.015 0.006"
              mass="0.01"/>
        <site name="hinge_cabinet_handle" pos="-0.38 -0.045 0" size="0.01" rgba="1 0 0 0"/>
      </body>
    </body>
  </worldbody>

  <!-- Grasps: activated by the controller when the closed gripper holds a handle. Anchors are
       rewritten at activation so nothing jumps. -->
  <equality>
    <connect name="grasp_microwave" body1="microwave_door" body2="column" anchor="0.29 -0.05 0"
             active="false" solref="0.02 1"/>
    <connect name="grasp_hinge_cabinet" body1="hinge_door" body2="column" anchor="-0.38 -0.045 0"
             active="false" solref="0.02 1"/>
    <connect name="grasp_slide_cabinet" body1="slide_door" body2="column" anchor="-0.08 -0.035 0"
             active="false" solref="0.02 1"/>
    <connect name="grasp_light_switch" body1="light_switch_body" body2="column"
             anchor="0 -0.028 0.055" active="false" solref="0.02 1"/>
    <connect name="grasp_knob_bottom" body1="knob_bottom_body" body2="column"
             anchor="0 -0.026 0.045" active="false" solref="0.02 1"/>
    <connect name="grasp_knob_top" body1="knob_top_body" body2="column" anchor="0 -0.026 0.045"
             active="false" solref="0.02 1"/>
    <weld name="grasp_kettle" body1="kettle_body" body2="column" active="false" solref="0.02 1"/>
  </equality>

  <actuator>
    <position name="act_x" joint="robot_x" kp="4000" ctrlrange="-0.72 0.72"/>
    <position name="act_y" joint="robot_y" kp="6000" ctrlrange="-0.35 0.53"/>
    <position name="act_z" joint="robot_z" kp="4000" ctrlrange="-0.95 -0.05"/>
    <position name="act_finger_l" joint="finger_l" kp="200" ctrlrange="0 0.022"/>
    <position name="act_finger_r" joint="finger_r" kp="200" ctrlrange="0 0.022"/>
  </actuator>
</mujoco>
