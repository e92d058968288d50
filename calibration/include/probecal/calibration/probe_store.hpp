// The probe library: one SQLite database (embedded) holding probes (Kirk, Spock, ...), rig
// configurations, calibration sweeps with every committed point and its raw samples, zero
// readings, numbered calibration versions per probe, and frequency-response records.
// WAL journal, foreign keys on, busy timeout, schema migrations by PRAGMA user_version
// (resources/sql/). Each Commit* call is one transaction, so a crash leaves a point either
// completely stored or absent. One ProbeStore per thread (it owns one connection).
//
// Durability: WAL with synchronous=NORMAL. A committed transaction survives a crash or SIGKILL
// of the process; a power loss or OS crash can lose the last few committed transactions (never
// corrupt the file, never keep half a point).
// Concurrency: several ProbeStore objects (threads or processes) may open one file; readers never
// wait, a writer waits up to 5 s (busy timeout) for another writer's transaction to finish.
// A ProbeStore is not thread-safe: use one per thread. A moved-from ProbeStore may only be
// destroyed or assigned to.
// Values: NaN is stored as NULL and reads back as a quiet NaN; a -0.0 in a point, statistics or
// frequency-response column reads back as +0.0 (SQLite stores integral REALs as integers). Raw
// samples keep every bit (their own little-endian blob).
// Errors: every failure is an Error whose `file` is the database path (Error::ToString() gives
// "<path>: <operation>: <what>"); constraint violations (duplicate names, missing rows) are
// kInvalidArgument, unreadable or foreign files kParse/kInvalidArgument, newer schemas
// kUnsupported, file-system and locking failures kIo.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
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
  std::string source_sha256;    // of the imported file (lower-case hex); empty for rig sweeps.
                                // A file is imported into a probe once (unique per probe).
  int planned_points = 0;
  SweepStatus status = SweepStatus::kPlanned;
  std::string status_message;  // the fault, for failed/interrupted sweeps
  std::string created_utc;
  std::string updated_utc;
};

struct CalibrationRecord {
  std::int64_t id = 0;
  std::int64_t probe_id = 0;
  int version = 0;         // 1, 2, ... per probe
  std::string method;      // "poly" | "local"
  std::string definition;  // coefficient definition
  std::string orders_json;
  std::string validation_json;          // the pooled validation report
  std::vector<std::int64_t> sweep_ids;  // the sweeps it was fitted from
  std::string software;
  std::string created_utc;
  std::string document_json;  // the complete calibration file (calibration_file.hpp)
};

// The settings of a store's own connection, as SQLite reports them (for diagnostics and tests).
struct StoreSettings {
  std::string journal_mode;  // "wal"
  bool foreign_keys = false;
  int synchronous = 0;  // 0 off, 1 normal, 2 full, 3 extra
  int busy_timeout_ms = 0;
  int user_version = 0;
  std::int32_t application_id = 0;
};

// One bias correction of one aircraft's flight (resources/sql/002_aircraft_biases.sql).
struct AircraftBiasRecord {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  std::int64_t id = 0;
  std::string aircraft, flight_id, created_utc, method, objective;
  double segment_t0_s = 0.0, segment_t1_s = 0.0;
  double delta_theta_deg = 0.0, delta_phi_deg = 0.0, delta_gamma_deg = 0.0, zeta = 1.0;
  double delta_t_s = 0.0;
  // Uncertainties in the same order (NaN: not known).
  std::array<double, 5> uncertainty{kUnknown, kUnknown, kUnknown, kUnknown, kUnknown};
  std::string probe_name, calibration_version, note;
};

class ProbeStore {
 public:
  // $XDG_DATA_HOME/probecal/probecal.db when XDG_DATA_HOME is set and absolute, else
  // $HOME/.local/share/probecal/probecal.db (the password database's home when HOME is unset).
  static std::filesystem::path DefaultPath();
  // kCreate: the file and its folder are made when missing (probe add, import, sweep);
  // kExisting: a missing library is the error "no such probe library" (every reading command:
  // a typo in --db must not leave an empty library and folders behind; issue 17).
  enum class Access { kCreate, kExisting };
  // Opens and migrates to the current schema. A file that is not a probecal database, or from
  // a newer schema, is an error naming it.
  static Result<ProbeStore> Open(const std::filesystem::path& path,
                                 Access access = Access::kCreate);

  ProbeStore(const ProbeStore&) = delete;
  ProbeStore& operator=(const ProbeStore&) = delete;
  ProbeStore(ProbeStore&&) noexcept;
  ProbeStore& operator=(ProbeStore&&) noexcept;
  ~ProbeStore();

  [[nodiscard]] const std::filesystem::path& path() const;
  [[nodiscard]] int schema_version() const;
  Result<std::string> IntegrityCheck();  // "ok" when healthy (integrity and foreign keys)
  Result<StoreSettings> Settings();

  // Runs `work` in one transaction: every store call inside it joins (as a savepoint), and
  // everything is committed when `work` succeeds or rolled back when it fails (or throws). Calls
  // may nest. Used e.g. by ImportPcfAsSweep (pcf_import.hpp) to store a file all or nothing.
  Status RunInTransaction(const std::function<Status()>& work);

  // Probes. Names are unique (case-sensitive); adding an existing name is an error. AddProbe
  // assigns the id, and created_utc unless one is given.
  Result<ProbeRecord> AddProbe(ProbeRecord probe);
  Result<ProbeRecord> FindProbe(std::string_view name);  // kInvalidArgument "no probe 'X'"
  Result<ProbeRecord> GetProbe(std::int64_t probe_id);
  Result<std::vector<ProbeRecord>> ListProbes();

  // Rig configurations, deduplicated by content: the sha256 of the canonical JSON (parsed and
  // re-dumped, so whitespace and member order do not matter). Adding a configuration that is
  // already stored returns the existing id (its first name and text are kept). Invalid JSON is an
  // error.
  Result<std::int64_t> AddRigConfig(std::string_view name, std::string_view config_json);
  Result<std::string> RigConfigJson(std::int64_t rig_config_id);  // as first added

  // Sweeps and their points.
  // Assigns id, created_utc and updated_utc; the probe (and rig configuration) must exist, and a
  // non-empty source_sha256 must not be stored for the probe yet.
  Result<SweepRecord> CreateSweep(SweepRecord sweep);
  Result<SweepRecord> GetSweep(std::int64_t sweep_id);
  Result<std::vector<SweepRecord>> ListSweeps(std::int64_t probe_id);  // by id
  // The probe's sweep imported from the file with this sha256, if any.
  Result<std::optional<SweepRecord>> FindSweepBySource(std::int64_t probe_id,
                                                       std::string_view source_sha256);
  // Sets status and message, and updated_utc to now.
  Status SetSweepStatus(std::int64_t sweep_id, SweepStatus status, std::string_view message = {});
  // Stores the point (and its raw samples, when given) in one transaction. A second commit of
  // the same (sweep, index) is an error and changes nothing.
  Status CommitPoint(std::int64_t sweep_id, const SweepPoint& point, const RawSamples* raw);
  // Crash tests: `hook` runs inside CommitPoint's transaction, after every insert and just
  // before COMMIT (e.g. to kill the process there). Empty: none.
  void SetBeforeCommitHook(std::function<void()> hook);
  Result<std::vector<SweepPoint>> LoadPoints(std::int64_t sweep_id);  // by index
  Result<std::vector<int>> CommittedIndices(std::int64_t sweep_id);   // ascending
  // Exactly as committed (bit for bit, NaN included); an error when the point has none.
  Result<RawSamples> LoadRawSamples(std::int64_t sweep_id, int index);
  Status SaveZero(std::int64_t sweep_id, const ZeroReading& zero);
  Result<std::vector<ZeroReading>> LoadZeros(std::int64_t sweep_id);  // by taken_ns, then saved

  // Calibration versions: AddCalibration assigns the next version number of the probe (max + 1,
  // inside the inserting transaction, so two writers never get the same number). The document is
  // stored as WriteCalibrationJson writes it; the sweeps must belong to the probe (duplicates are
  // dropped; sweep_ids come back ascending). created_utc and software are the document's
  // provenance (now, when its created_utc is empty).
  Result<CalibrationRecord> AddCalibration(std::int64_t probe_id,
                                           const CalibrationDocument& document,
                                           const std::vector<std::int64_t>& sweep_ids);
  // The given version, or the latest when empty; kInvalidArgument when there is none.
  Result<CalibrationRecord> GetCalibration(std::int64_t probe_id, std::optional<int> version = {});
  Result<std::vector<CalibrationRecord>> ListCalibrations(std::int64_t probe_id);  // by version

  // Per-aircraft bias-correction records (paper 000's Delta-epsilon, issue 6). AddAircraftBias
  // assigns id and created_utc (unless given); the aircraft name must not be empty, zeta > 0
  // and the segment non-empty. The latest record of an aircraft is the one with the highest id;
  // FindAircraftBias(name) errors "no bias record for aircraft 'X'" when there is none.
  Result<AircraftBiasRecord> AddAircraftBias(AircraftBiasRecord record);
  Result<std::vector<AircraftBiasRecord>> ListAircraftBiases(std::string_view aircraft);  // by id
  Result<AircraftBiasRecord> FindAircraftBias(std::string_view aircraft,
                                              std::optional<std::int64_t> id = {});

  // Frequency response of a probe's measurement chain (latest wins).
  Status SaveFrequencyResponse(std::int64_t probe_id, const FrequencyResponse& response);
  Result<std::optional<FrequencyResponse>> LatestFrequencyResponse(std::int64_t probe_id);

 private:
  struct Impl;
  explicit ProbeStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace probecal::calibration
