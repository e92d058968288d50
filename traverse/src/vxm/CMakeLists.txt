# sources of traverse/src/vxm (owned by its area): Velmex VXM codec, simulator, driver
target_sources(probecal_traverse PRIVATE
  vxm_codec.cpp
  vxm_motion.cpp
  vxm_device.cpp
  vxm_device_faults.cpp
  vxm_controller.cpp
  vxm_controller_io.cpp
)
