// Per-aircraft bias-correction records (probe_store.hpp, resources/sql/002_aircraft_biases.sql).
#include <cmath>

#include "store_impl.hpp"

namespace probecal::calibration {
namespace {

// The columns ReadRecord reads, in its order (a macro so the queries stay string literals).
#define PROBECAL_AIRCRAFT_BIAS_COLUMNS                                                         \
  "id, aircraft, flight_id, created_utc, method, objective, segment_t0_s, segment_t1_s, "      \
  "delta_theta_deg, delta_phi_deg, delta_gamma_deg, zeta, delta_t_s, u_delta_theta_deg, "      \
  "u_delta_phi_deg, u_delta_gamma_deg, u_zeta, u_delta_t_s, probe_name, calibration_version, " \
  "note"

AircraftBiasRecord ReadRecord(const store::Statement& st) {
  AircraftBiasRecord r;
  r.id = st.Int64(0);
  r.aircraft = st.Text(1);
  r.flight_id = st.Text(2);
  r.created_utc = st.Text(3);
  r.method = st.Text(4);
  r.objective = st.Text(5);
  r.segment_t0_s = st.Double(6);
  r.segment_t1_s = st.Double(7);
  r.delta_theta_deg = st.Double(8);
  r.delta_phi_deg = st.Double(9);
  r.delta_gamma_deg = st.Double(10);
  r.zeta = st.Double(11);
  r.delta_t_s = st.Double(12);
  for (int k = 0; k < 5; ++k) r.uncertainty[static_cast<std::size_t>(k)] = st.Double(13 + k);
  r.probe_name = st.Text(18);
  r.calibration_version = st.Text(19);
  r.note = st.Text(20);
  return r;
}

}  // namespace

Result<AircraftBiasRecord> ProbeStore::AddAircraftBias(AircraftBiasRecord r) {
  store::Connection& db = impl_->db;
  const std::string op = "add the bias record of aircraft '" + r.aircraft + "'";
  const auto bad = [&](const char* what) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": " + what));
  };
  if (r.aircraft.empty()) return bad("empty aircraft name");
  if (!(r.zeta > 0.0) || !std::isfinite(r.zeta)) return bad("zeta must be > 0");
  if (!(r.segment_t1_s > r.segment_t0_s)) return bad("empty segment");
  for (double v : {r.delta_theta_deg, r.delta_phi_deg, r.delta_gamma_deg, r.delta_t_s}) {
    if (!std::isfinite(v)) return bad("a bias is not finite");
  }
  if (r.created_utc.empty()) r.created_utc = store::NowUtc();
  auto st = db.Prepare(
      "INSERT INTO aircraft_biases (aircraft, flight_id, created_utc, method, objective, "
      "segment_t0_s, segment_t1_s, delta_theta_deg, delta_phi_deg, delta_gamma_deg, zeta, "
      "delta_t_s, u_delta_theta_deg, u_delta_phi_deg, u_delta_gamma_deg, u_zeta, u_delta_t_s, "
      "probe_name, calibration_version, note) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
      "?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20)",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, r.aircraft)
      .Bind(2, r.flight_id)
      .Bind(3, r.created_utc)
      .Bind(4, r.method)
      .Bind(5, r.objective)
      .Bind(6, r.segment_t0_s)
      .Bind(7, r.segment_t1_s)
      .Bind(8, r.delta_theta_deg)
      .Bind(9, r.delta_phi_deg)
      .Bind(10, r.delta_gamma_deg)
      .Bind(11, r.zeta)
      .Bind(12, r.delta_t_s);
  for (int k = 0; k < 5; ++k) st->Bind(13 + k, r.uncertainty[static_cast<std::size_t>(k)]);
  st->Bind(18, r.probe_name).Bind(19, r.calibration_version).Bind(20, r.note);
  if (auto ok = st->Run(); !ok) return std::unexpected(ok.error());
  r.id = sqlite3_last_insert_rowid(db.handle());
  return r;
}

Result<std::vector<AircraftBiasRecord>> ProbeStore::ListAircraftBiases(std::string_view aircraft) {
  store::Connection& db = impl_->db;
  auto st = db.Prepare("SELECT " PROBECAL_AIRCRAFT_BIAS_COLUMNS
                       " FROM aircraft_biases WHERE aircraft = ?1 ORDER BY id",
                       "list the bias records of aircraft '" + std::string(aircraft) + "'");
  if (!st) return std::unexpected(st.error());
  st->Bind(1, aircraft);
  std::vector<AircraftBiasRecord> out;
  for (;;) {
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    out.push_back(ReadRecord(*st));
  }
  return out;
}

Result<AircraftBiasRecord> ProbeStore::FindAircraftBias(std::string_view aircraft,
                                                        std::optional<std::int64_t> id) {
  store::Connection& db = impl_->db;
  const std::string op = "find the bias record of aircraft '" + std::string(aircraft) + "'";
  auto st = db.Prepare("SELECT " PROBECAL_AIRCRAFT_BIAS_COLUMNS
                       " FROM aircraft_biases WHERE aircraft = ?1 AND (?2 IS NULL OR id = ?2)"
                       " ORDER BY id DESC LIMIT 1",
                       op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, aircraft).Bind(2, id);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument,
                                      "no bias record " +
                                          (id ? std::to_string(*id) + " " : std::string()) +
                                          "for aircraft '" + std::string(aircraft) + "'"));
  }
  return ReadRecord(*st);
}

}  // namespace probecal::calibration
