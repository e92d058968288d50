# Instrument file codecs: VectorNav VN-300 binary packets (and VN ASCII lines), iMet-XQ/XQ2
# logs, and our probe DAQ and sonic anemometer CSV files. Plain C++, no extra dependencies.
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/vn300_layout.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vn300_packet.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vn300_stream.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vn_ascii.cpp
)
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/civil_time.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/csv_preamble.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imet_xq.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/probe_daq.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sonic.cpp
)
