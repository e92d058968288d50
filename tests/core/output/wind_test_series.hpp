// Test helpers for the wind files: a synthetic WindSeries with NaNs and flags, a scratch folder,
// and a NetCDF header dump through the ncdump tool.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "probecal/core/flight/streams.hpp"

namespace probecal::output::testing {

// `n` rows at 10 Hz from 2023-03-27T02:58:04Z: a slow climbing orbit in a 5 m/s south-westerly
// with turbulence; temperature, RH and pressure NaN in every 7th row (RH only in every 5th), the
// angles NaN in every 11th; flags cycling through the ApplyFlag bits.
flight::WindSeries SyntheticWindSeries(std::size_t n, unsigned seed = 1);
flight::WindProvenance SyntheticProvenance();

// Same values, NaN in the same places (bitwise comparison of NaN-free values).
bool SameColumn(const std::vector<double>& a, const std::vector<double>& b);

class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] int EntryCount() const;

 private:
  std::filesystem::path path_;
};

// `ncdump <args> <file>` output, or nullopt when ncdump is not installed.
std::optional<std::string> Ncdump(const std::string& args, const std::filesystem::path& file);

}  // namespace probecal::output::testing
