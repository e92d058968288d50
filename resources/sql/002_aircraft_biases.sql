-- Per-aircraft bias-correction records (issue 6): the Delta-epsilon of paper 000 that a
-- correction found on one flight, with its uncertainties and where it came from, so it can be
-- applied to other flights of the same aircraft (paper 000 Table 1 finds them stable).
CREATE TABLE aircraft_biases (
  id INTEGER PRIMARY KEY,
  aircraft TEXT NOT NULL CHECK (length(aircraft) > 0),
  flight_id TEXT NOT NULL DEFAULT '',
  created_utc TEXT NOT NULL,
  method TEXT NOT NULL,
  objective TEXT NOT NULL,
  segment_t0_s REAL NOT NULL,
  segment_t1_s REAL NOT NULL CHECK (segment_t1_s > segment_t0_s),
  delta_theta_deg REAL NOT NULL,
  delta_phi_deg REAL NOT NULL,
  delta_gamma_deg REAL NOT NULL,
  zeta REAL NOT NULL CHECK (zeta > 0),
  delta_t_s REAL NOT NULL,
  -- Reported uncertainties (NULL: not known).
  u_delta_theta_deg REAL,
  u_delta_phi_deg REAL,
  u_delta_gamma_deg REAL,
  u_zeta REAL,
  u_delta_t_s REAL,
  probe_name TEXT NOT NULL DEFAULT '',
  calibration_version TEXT NOT NULL DEFAULT '',
  note TEXT NOT NULL DEFAULT ''
);
CREATE INDEX aircraft_biases_by_aircraft ON aircraft_biases (aircraft, id);
