# The rig layer: axes in degrees, traverse kinematics and safety rules, channel maps, the
# probe-in-tunnel simulation, rig configuration.
target_sources(probecal_traverse PRIVATE
  axis.cpp
  channel_map.cpp
  pitch_yaw_traverse.cpp
  probe_in_tunnel.cpp
  rig.cpp
  rig_config.cpp
  simulated_rig.cpp
  traverse_kinematics.cpp
)
