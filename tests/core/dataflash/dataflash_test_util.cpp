#include "dataflash_test_util.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "probecal/core/file_io.hpp"

namespace probecal::dataflash::testing {

std::string LoadFixture(const std::string& name) {
  auto bytes = ReadFileBytes(std::string(PROBECAL_TEST_DATA_DIR) + "/flight/ardupilot/" + name);
  EXPECT_TRUE(bytes.has_value()) << name;
  return bytes ? *bytes : std::string();
}

std::string FmtRecord(std::uint8_t type, std::uint8_t length, std::string_view name,
                      std::string_view format, std::string_view columns) {
  std::string record = "\xA3\x95\x80";
  record += static_cast<char>(type);
  record += static_cast<char>(length);
  const auto padded = [&](std::string_view text, std::size_t size) {
    std::string out(size, '\0');
    std::memcpy(out.data(), text.data(), std::min(size, text.size()));
    record += out;
  };
  padded(name, 4);
  padded(format, 16);
  padded(columns, 64);
  return record;
}

long FindRow(const logs::LogMessage& message, double time_s) {
  for (std::size_t i = 0; i < message.rows(); ++i) {
    if (message.time_s[i] == time_s) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace probecal::dataflash::testing
