// ProbeStore: numbered calibration versions per probe and the frequency responses of its
// measurement chain. A calibration row keeps the complete calibration file (the document the
// flight pipeline reads) plus denormalised columns for listing; its version is max + 1 of the
// probe, taken inside the inserting transaction (BEGIN IMMEDIATE), so concurrent writers cannot
// both get the same number and UNIQUE(probe_id, version) is never the first line of defence.
#include <algorithm>

#include "../report_json.hpp"
#include "store_impl.hpp"

namespace probecal::calibration {

using store::Statement;
using store::Transaction;

namespace {

struct Denormalised {
  std::string document;
  std::string method;
  std::string definition;
  std::string orders;
  std::string validation;
};

// JSON forms of the document; nlohmann throws (e.g. on invalid UTF-8), so this is a boundary.
Result<Denormalised> Describe(const CalibrationDocument& d) {
  try {
    Denormalised out;
    out.document = WriteCalibrationJson(d);
    out.method = MethodsToText(d.calibration.speeds.front().methods);
    out.definition = std::string(ToString(d.calibration.coefficients));
    nlohmann::json orders = nlohmann::json::array();
    for (const SpeedCalibration& s : d.calibration.speeds) {
      nlohmann::json o = report_json::OrdersToJson(s.Orders());
      o["mach_nominal"] = json_support::Num(s.conditions.mach_nominal);
      orders.push_back(std::move(o));
    }
    out.orders = orders.dump();
    out.validation = d.validation ? report_json::ValidationToJson(*d.validation).dump() : "null";
    return out;
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kParse, std::string("cannot write the document: ") + e.what());
  }
}

CalibrationRecord ReadCalibration(const Statement& st) {
  CalibrationRecord c;
  c.id = st.Int64(0);
  c.probe_id = st.Int64(1);
  c.version = st.Int(2);
  c.method = st.Text(3);
  c.definition = st.Text(4);
  c.orders_json = st.Text(5);
  c.validation_json = st.Text(6);
  c.software = st.Text(7);
  c.created_utc = st.Text(8);
  c.document_json = st.Text(9);
  return c;
}

Status LoadSweepIds(store::Connection& db, CalibrationRecord& c, std::string_view operation) {
  auto st = db.Prepare(
      "SELECT sweep_id FROM calibration_sweeps WHERE calibration_id = ?1 ORDER BY sweep_id",
      operation);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, c.id);
  for (;;) {
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) return {};
    c.sweep_ids.push_back(st->Int64(0));
  }
}

// Runs a calibration SELECT (columns as ReadCalibration) and attaches the sweep ids.
Result<std::vector<CalibrationRecord>> ReadCalibrations(store::Connection& db, Statement& st,
                                                        std::string_view operation) {
  std::vector<CalibrationRecord> out;
  for (;;) {
    auto row = st.Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    out.push_back(ReadCalibration(st));
  }
  for (CalibrationRecord& c : out) {
    if (auto ok = LoadSweepIds(db, c, operation); !ok) return std::unexpected(ok.error());
  }
  return out;
}

}  // namespace

Result<CalibrationRecord> ProbeStore::AddCalibration(std::int64_t probe_id,
                                                     const CalibrationDocument& document,
                                                     const std::vector<std::int64_t>& sweep_ids) {
  store::Connection& db = impl_->db;
  const std::string op = "add a calibration of probe id " + std::to_string(probe_id);
  if (document.calibration.speeds.empty()) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": it has no speeds"));
  }
  if (auto ok = document.calibration.Validate(); !ok) {
    return std::unexpected(db.Failure(ok.error().code, op + ": " + ok.error().message));
  }
  auto text = Describe(document);
  if (!text)
    return std::unexpected(db.Failure(text.error().code, op + ": " + text.error().message));

  CalibrationRecord c;
  c.probe_id = probe_id;
  c.method = text->method;
  c.definition = text->definition;
  c.orders_json = text->orders;
  c.validation_json = text->validation;
  c.software = document.provenance.software;
  c.created_utc =
      document.provenance.created_utc.empty() ? store::NowUtc() : document.provenance.created_utc;
  c.document_json = std::move(text->document);
  c.sweep_ids = sweep_ids;
  std::sort(c.sweep_ids.begin(), c.sweep_ids.end());
  c.sweep_ids.erase(std::unique(c.sweep_ids.begin(), c.sweep_ids.end()), c.sweep_ids.end());

  auto tx = Transaction::Begin(db, Transaction::Mode::kWrite, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireProbe(db, probe_id, op); !ok) return std::unexpected(ok.error());
  for (std::int64_t sweep_id : c.sweep_ids) {
    auto st = db.Prepare("SELECT probe_id FROM sweeps WHERE id = ?1", op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, sweep_id);
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row || st->Int64(0) != probe_id) {
      return std::unexpected(
          db.Failure(ErrorCode::kInvalidArgument,
                     op + ": " +
                         (*row ? "sweep " + std::to_string(sweep_id) + " belongs to another probe"
                               : "no sweep " + std::to_string(sweep_id))));
    }
  }
  {
    auto st = db.Prepare(
        "SELECT COALESCE(MAX(version), 0) + 1 FROM calibrations WHERE probe_id = ?1", op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, probe_id);
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    c.version = st->Int(0);
  }
  {
    auto st = db.Prepare(
        "INSERT INTO calibrations (probe_id, version, method, definition, orders_json, "
        "validation_json, software, created_utc, document_json) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
        op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, probe_id)
        .Bind(2, c.version)
        .Bind(3, c.method)
        .Bind(4, c.definition)
        .Bind(5, c.orders_json)
        .Bind(6, c.validation_json)
        .Bind(7, c.software)
        .Bind(8, c.created_utc)
        .Bind(9, c.document_json);
    if (auto ok = st->Run(); !ok) return std::unexpected(ok.error());
  }
  c.id = sqlite3_last_insert_rowid(db.handle());
  for (std::int64_t sweep_id : c.sweep_ids) {
    auto st =
        db.Prepare("INSERT INTO calibration_sweeps (calibration_id, sweep_id) VALUES (?1, ?2)", op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, c.id).Bind(2, sweep_id);
    if (auto ok = st->Run(); !ok) return std::unexpected(ok.error());
  }
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return c;
}

Result<CalibrationRecord> ProbeStore::GetCalibration(std::int64_t probe_id,
                                                     std::optional<int> version) {
  store::Connection& db = impl_->db;
  const std::string op = "read calibration " +
                         (version ? "version " + std::to_string(*version) : std::string("latest")) +
                         " of probe id " + std::to_string(probe_id);
  auto tx = Transaction::Begin(db, Transaction::Mode::kRead, op);
  if (!tx) return std::unexpected(tx.error());
  auto probe = GetProbe(probe_id);
  if (!probe) return std::unexpected(probe.error());
  constexpr const char* kColumns =
      "SELECT id, probe_id, version, method, definition, orders_json, validation_json, software, "
      "created_utc, document_json FROM calibrations WHERE probe_id = ?1 ";
  static const std::string by_version = std::string(kColumns) + "AND version = ?2";
  static const std::string latest = std::string(kColumns) + "ORDER BY version DESC LIMIT 1";
  auto st = db.Prepare(version ? by_version.c_str() : latest.c_str(), op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, probe_id);
  if (version) st->Bind(2, *version);
  auto found = ReadCalibrations(db, *st, op);
  if (!found) return std::unexpected(found.error());
  if (found->empty()) {
    std::string what = "probe '" + probe->name + "' has no calibration";
    if (version) {
      what += " version " + std::to_string(*version);
      auto all = ListCalibrations(probe_id);
      if (all && !all->empty()) {
        what += " (versions 1.." + std::to_string(all->back().version) + " exist)";
      } else {
        what += " (it has none)";
      }
    } else {
      what += "s";
    }
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, what));
  }
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return std::move(found->front());
}

Result<std::vector<CalibrationRecord>> ProbeStore::ListCalibrations(std::int64_t probe_id) {
  store::Connection& db = impl_->db;
  const std::string op = "list the calibrations of probe id " + std::to_string(probe_id);
  auto tx = Transaction::Begin(db, Transaction::Mode::kRead, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireProbe(db, probe_id, op); !ok) return std::unexpected(ok.error());
  auto st = db.Prepare(
      "SELECT id, probe_id, version, method, definition, orders_json, validation_json, software, "
      "created_utc, document_json FROM calibrations WHERE probe_id = ?1 ORDER BY version",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, probe_id);
  auto out = ReadCalibrations(db, *st, op);
  if (!out) return std::unexpected(out.error());
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return out;
}

// ---- Frequency responses ---------------------------------------------------------------------

Status ProbeStore::SaveFrequencyResponse(std::int64_t probe_id, const FrequencyResponse& r) {
  store::Connection& db = impl_->db;
  const std::string op = "save a frequency response of probe id " + std::to_string(probe_id);
  if (r.samples < 0) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": negative samples"));
  }
  auto tx = Transaction::Begin(db, Transaction::Mode::kWrite, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireProbe(db, probe_id, op); !ok) return ok;
  {
    auto st = db.Prepare(
        "INSERT INTO frequency_responses (probe_id, natural_frequency_hz, damping_ratio, "
        "delay_s, gain, natural_frequency_sigma_hz, damping_ratio_sigma, delay_sigma_s, "
        "rms_residual, samples, source, step_size, step_size_sigma, gain_sigma, bandwidth_hz, "
        "pressure_column, created_utc) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17)",
        op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, probe_id)
        .Bind(2, r.natural_frequency_hz)
        .Bind(3, r.damping_ratio)
        .Bind(4, r.delay_s)
        .Bind(5, r.gain)
        .Bind(6, r.natural_frequency_sigma_hz)
        .Bind(7, r.damping_ratio_sigma)
        .Bind(8, r.delay_sigma_s)
        .Bind(9, r.rms_residual)
        .Bind(10, r.samples)
        .Bind(11, r.source)
        .Bind(12, r.step_size)
        .Bind(13, r.step_size_sigma)
        .Bind(14, r.gain_sigma)
        .Bind(15, r.bandwidth_hz)
        .Bind(16, r.column)
        .Bind(17, store::NowUtc());
    if (auto ok = st->Run(); !ok) return ok;
  }
  return tx->Commit();
}

Result<std::optional<FrequencyResponse>> ProbeStore::LatestFrequencyResponse(
    std::int64_t probe_id) {
  store::Connection& db = impl_->db;
  const std::string op = "read the frequency response of probe id " + std::to_string(probe_id);
  auto tx = Transaction::Begin(db, Transaction::Mode::kRead, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireProbe(db, probe_id, op); !ok) return std::unexpected(ok.error());
  auto st = db.Prepare(
      "SELECT natural_frequency_hz, damping_ratio, delay_s, gain, natural_frequency_sigma_hz, "
      "damping_ratio_sigma, delay_sigma_s, rms_residual, samples, source, step_size, "
      "step_size_sigma, gain_sigma, bandwidth_hz, pressure_column FROM frequency_responses WHERE "
      "probe_id = ?1 ORDER BY id DESC LIMIT 1",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, probe_id);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) return std::optional<FrequencyResponse>();
  FrequencyResponse r;
  r.natural_frequency_hz = st->Double(0);
  r.damping_ratio = st->Double(1);
  r.delay_s = st->Double(2);
  r.gain = st->Double(3);
  r.natural_frequency_sigma_hz = st->Double(4);
  r.damping_ratio_sigma = st->Double(5);
  r.delay_sigma_s = st->Double(6);
  r.rms_residual = st->Double(7);
  r.samples = st->Int(8);
  r.source = st->Text(9);
  r.step_size = st->Double(10);
  r.step_size_sigma = st->Double(11);
  r.gain_sigma = st->Double(12);
  r.bandwidth_hz = st->Double(13);
  r.column = st->Text(14);
  return std::optional<FrequencyResponse>(std::move(r));
}

}  // namespace probecal::calibration
