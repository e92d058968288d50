# sources of traverse/src/acquisition (owned by its area): the DSA3217 and serial-streamer
# pressure scanners, their pure codecs and their simulators.
target_sources(probecal_traverse PRIVATE
  block_assembler.cpp
  dsa3217_codec.cpp
  dsa3217_device.cpp
  dsa3217_scanner.cpp
  dsa3217_splitter.cpp
  streamer_codec.cpp
  streamer_device.cpp
  streamer_scanner.cpp
)
