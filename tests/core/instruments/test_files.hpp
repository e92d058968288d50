// Reads a fixture from tests/data into a string (empty when missing, so the test fails loudly).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace probecal::instruments::testing {

inline std::string ReadFixture(const std::string& relative) {
  std::ifstream in(std::string(PROBECAL_TEST_DATA_DIR) + "/" + relative, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

}  // namespace probecal::instruments::testing
