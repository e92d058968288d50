// Whole-file reads and all-or-nothing writes. A failed or interrupted write never leaves a
// half-written output behind: bytes go to a temporary file beside the target, are flushed, and
// the temporary is renamed over the target only when everything succeeded.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal {

Result<std::string> ReadFileBytes(const std::filesystem::path& path);

Status WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace probecal
