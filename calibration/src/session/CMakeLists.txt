# Session objects: the rig on its own device thread (the GUI's way to the hardware) and the
# sweep setup shared by `probecal sweep` and the GUI.
target_sources(probecal_calibration PRIVATE
  sweep_setup.cpp
  rig_session.cpp
  rig_session_sweep.cpp
)
