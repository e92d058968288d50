// Progress reporting for long work. The callback receives the completed fraction (0..1) and a
// short stage label, and returns false to ask the work to stop; the work then returns an Error
// with ErrorCode::kCancelled at its next check. The GUI turns it into a progress bar with ETA,
// the CLI into a progress line on stderr.
#pragma once

#include <functional>
#include <string_view>

namespace probecal {

using ProgressCallback = std::function<bool(double fraction, std::string_view stage)>;

// Calls `progress` if set; true means "carry on".
inline bool ReportProgress(const ProgressCallback& progress, double fraction,
                           std::string_view stage) {
  return !progress || progress(fraction, stage);
}

}  // namespace probecal
