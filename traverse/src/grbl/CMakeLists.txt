# sources of traverse/src/grbl (owned by its area): GRBL 1.1 codec, simulator and driver
target_sources(probecal_traverse PRIVATE
  grbl_codec.cpp
  grbl_codec_format.cpp
  grbl_gcode.cpp
  grbl_device.cpp
  grbl_device_api.cpp
  grbl_device_lines.cpp
  grbl_controller.cpp
  grbl_controller_io.cpp
  grbl_controller_status.cpp
)
