// The probe library: one SQLite database (embedded) holding probes (Kirk, Spock, ...), rig
// configurations, calibration sweeps with every committed point and its raw samples, zero
// readings, numbered calibration versions per probe, and frequency-response records.
// WAL journal, foreign keys on, busy timeout, schema migrations by PRAGMA user_version
// (resources/sql/). Each Commit* call is one transaction, so a crash leaves a point either
// completely stored or absent. One ProbeStore per thread (it owns one connection).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/sweep_point.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/frequency_response.hpp"

namespace probecal::calibration {

struct ProbeRecord {
  std::int64_t id = 0;
  std::string name;    // unique, e.g. "Kirk"
  std::string serial;  // e.g. "16328-11"
  int holes = 5;
  std::string geometry;  // tip shape and size, free text or JSON
  std::string notes;
  std::string created_utc;
};

enum class SweepStatus : int { kPlanned, kRunning, kInterrupted, kAborted, kFailed, kComplete };
std::string_view ToString(SweepStatus status);  // "planned" | "running" | ... | "complete"

struct SweepRecord {
  std::int64_t id = 0;
  std::int64_t probe_id = 0;
  std::optional<std::int64_t> rig_config_id;
  std::string plan_json;        // the validated sweep plan, as given
  std::string conditions_json;  // tunnel target, simulator seed, anything needed to resume
  std::string source;           // "rig" or "pcf:<file>"
  int planned_points = 0;
  SweepStatus status = SweepStatus::kPlanned;
  std::string status_message;   // the fault, for failed/interrupted sweeps
  std::string created_utc;
  std::string updated_utc;
};

struct CalibrationRecord {
  std::int64_t id = 0;
  std::int64_t probe_id = 0;
  int version = 0;  // 1, 2, ... per probe
  std::string method;       // "poly" | "local"
  std::string definition;   // coefficient definition
  std::string orders_json;
  std::string validation_json;  // the pooled validation report
  std::vector<std::int64_t> sweep_ids;  // the sweeps it was fitted from
  std::string software;
  std::string created_utc;
  std::string document_json;  // the complete calibration file (calibration_file.hpp)
};

class ProbeStore {
 public:
  // $XDG_DATA_HOME/probecal/probecal.db, else ~/.local/share/probecal/probecal.db.
  static std::filesystem::path DefaultPath();
  // Opens (creating the file and its folder if needed) and migrates to the current schema.
  // A file that is not a probecal database, or from a newer schema, is an error naming it.
  static Result<ProbeStore> Open(const std::filesystem::path& path);

  ProbeStore(ProbeStore&&) noexcept;
  ProbeStore& operator=(ProbeStore&&) noexcept;
  ~ProbeStore();

  [[nodiscard]] const std::filesystem::path& path() const;
  [[nodiscard]] int schema_version() const;
  Result<std::string> IntegrityCheck();  // "ok" when healthy

  // Probes. Names are unique (case-sensitive); adding an existing name is an error.
  Result<ProbeRecord> AddProbe(ProbeRecord probe);
  Result<ProbeRecord> FindProbe(std::string_view name);  // kInvalidArgument "no probe 'X'"
  Result<std::vector<ProbeRecord>> ListProbes();

  // Rig configurations, deduplicated by content.
  Result<std::int64_t> AddRigConfig(std::string_view name, std::string_view config_json);

  // Sweeps and their points.
  Result<SweepRecord> CreateSweep(SweepRecord sweep);
  Result<SweepRecord> GetSweep(std::int64_t sweep_id);
  Result<std::vector<SweepRecord>> ListSweeps(std::int64_t probe_id);
  Status SetSweepStatus(std::int64_t sweep_id, SweepStatus status, std::string_view message = {});
  // Stores the point (and its raw samples, when given) in one transaction. A second commit of
  // the same (sweep, index) is an error and changes nothing.
  Status CommitPoint(std::int64_t sweep_id, const SweepPoint& point, const RawSamples* raw);
  Result<std::vector<SweepPoint>> LoadPoints(std::int64_t sweep_id);  // by index
  Result<std::vector<int>> CommittedIndices(std::int64_t sweep_id);   // ascending
  Result<RawSamples> LoadRawSamples(std::int64_t sweep_id, int index);
  Status SaveZero(std::int64_t sweep_id, const ZeroReading& zero);
  Result<std::vector<ZeroReading>> LoadZeros(std::int64_t sweep_id);

  // Calibration versions: AddCalibration assigns the next version number of the probe.
  Result<CalibrationRecord> AddCalibration(std::int64_t probe_id,
                                           const CalibrationDocument& document,
                                           const std::vector<std::int64_t>& sweep_ids);
  // The given version, or the latest when empty.
  Result<CalibrationRecord> GetCalibration(std::int64_t probe_id, std::optional<int> version = {});
  Result<std::vector<CalibrationRecord>> ListCalibrations(std::int64_t probe_id);

  // Frequency response of a probe's measurement chain (latest wins).
  Status SaveFrequencyResponse(std::int64_t probe_id, const FrequencyResponse& response);
  Result<std::optional<FrequencyResponse>> LatestFrequencyResponse(std::int64_t probe_id);

 private:
  struct Impl;
  explicit ProbeStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace probecal::calibration
