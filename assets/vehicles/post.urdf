<?xml version="1.0"?>
<!-- UATV, optimised track (paper Table 5). Hull plus four track modules pitching about a point on their ground run; 40 kN in all, 10 kN per track.
     The rear modules run inboard of the front ones so that every track meets unbroken soil,
     as the paper's single-track model has each track compact its own path.
     Each module's mass is lumped at its pivot so that on a slope its weight puts no pitching
     moment on it (the paper's model has uniform pressure along the track).
     Track, grouser and drivetrain data: the sidecar named by <uatv_tracks>. -->
<robot name="uatv-post">
  <uatv_tracks file="post.tracks.toml"/>
  <link name="hull">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="2478.864852"/>
      <inertia ixx="603.190447" ixy="0" ixz="0" iyy="1264.221074" iyz="0" izz="1718.679631"/></inertial>
    <visual><geometry><box size="2.4 1.6 0.6"/></geometry></visual>
  </link>
  <link name="track_fl">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="400.000000"/>
      <inertia ixx="7.936667" ixy="0" ixz="0" iyy="49.713333" iyz="0" izz="49.483333"/></inertial>
    <visual><origin xyz="0 0 0.175" rpy="0 0 0"/><geometry><box size="1.1700 0.3400 0.35"/></geometry></visual>
  </link>
  <joint name="pitch_fl" type="revolute">
    <parent link="hull"/><child link="track_fl"/>
    <origin xyz="0.8 0.85 -0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.35" upper="0.35" effort="1e5" velocity="10"/>
  </joint>
  <link name="track_fr">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="400.000000"/>
      <inertia ixx="7.936667" ixy="0" ixz="0" iyy="49.713333" iyz="0" izz="49.483333"/></inertial>
    <visual><origin xyz="0 0 0.175" rpy="0 0 0"/><geometry><box size="1.1700 0.3400 0.35"/></geometry></visual>
  </link>
  <joint name="pitch_fr" type="revolute">
    <parent link="hull"/><child link="track_fr"/>
    <origin xyz="0.8 -0.85 -0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.35" upper="0.35" effort="1e5" velocity="10"/>
  </joint>
  <link name="track_rl">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="400.000000"/>
      <inertia ixx="7.936667" ixy="0" ixz="0" iyy="49.713333" iyz="0" izz="49.483333"/></inertial>
    <visual><origin xyz="0 0 0.175" rpy="0 0 0"/><geometry><box size="1.1700 0.3400 0.35"/></geometry></visual>
  </link>
  <joint name="pitch_rl" type="revolute">
    <parent link="hull"/><child link="track_rl"/>
    <origin xyz="-0.8 0.45 -0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.35" upper="0.35" effort="1e5" velocity="10"/>
  </joint>
  <link name="track_rr">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="400.000000"/>
      <inertia ixx="7.936667" ixy="0" ixz="0" iyy="49.713333" iyz="0" izz="49.483333"/></inertial>
    <visual><origin xyz="0 0 0.175" rpy="0 0 0"/><geometry><box size="1.1700 0.3400 0.35"/></geometry></visual>
  </link>
  <joint name="pitch_rr" type="revolute">
    <parent link="hull"/><child link="track_rr"/>
    <origin xyz="-0.8 -0.45 -0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.35" upper="0.35" effort="1e5" velocity="10"/>
  </joint>
</robot>
