-- probecal probe library, schema version 1 (PRAGMA user_version = 1).
--
-- Applied by calibration/src/store/migrations.cpp inside one transaction, after which
-- user_version and application_id are set. Files in this folder are named NNN_what.sql and are
-- applied in order; NNN is the user_version the file brings the database to. A migration is never
-- edited once released: later changes are new files.
--
-- Conventions: STRICT tables; times are ISO 8601 UTC text ("2026-12-12T14:00:00.123Z"); angles in
-- degrees, pressures in Pa, times on the rig clock in ns. A NULL in a REAL column is a NaN of the
-- C++ value (SQLite stores NaN as NULL). Enumerations are stored as their lower-case names so the
-- file reads well in the sqlite3 shell.

-- The probes of the library (Kirk, Spock, ...).
CREATE TABLE probes (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE CHECK (name <> ''),
  serial TEXT NOT NULL DEFAULT '',
  holes INTEGER NOT NULL DEFAULT 5 CHECK (holes > 0),
  geometry TEXT NOT NULL DEFAULT '',
  notes TEXT NOT NULL DEFAULT '',
  created_utc TEXT NOT NULL
) STRICT;

-- Rig configurations as used by sweeps, stored once per content (sha256 of the canonical JSON).
CREATE TABLE rig_configs (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  sha256 TEXT NOT NULL UNIQUE CHECK (length(sha256) = 64),
  config_json TEXT NOT NULL,
  created_utc TEXT NOT NULL
) STRICT;

-- Calibration sweeps: a rig run of a plan, or an imported wind-tunnel file.
CREATE TABLE sweeps (
  id INTEGER PRIMARY KEY,
  probe_id INTEGER NOT NULL REFERENCES probes (id) ON DELETE CASCADE,
  rig_config_id INTEGER REFERENCES rig_configs (id),  -- a used configuration cannot be deleted
  plan_json TEXT NOT NULL,
  conditions_json TEXT NOT NULL,
  source TEXT NOT NULL,         -- "rig" or "pcf:<file>"
  source_sha256 TEXT,           -- of the imported file; NULL for rig sweeps
  planned_points INTEGER NOT NULL CHECK (planned_points >= 0),
  status TEXT NOT NULL CHECK (status IN ('planned', 'running', 'interrupted', 'aborted',
                                         'failed', 'complete')),
  status_message TEXT NOT NULL DEFAULT '',
  created_utc TEXT NOT NULL,
  updated_utc TEXT NOT NULL
) STRICT;
CREATE INDEX sweeps_by_probe ON sweeps (probe_id);
CREATE INDEX sweeps_by_rig_config ON sweeps (rig_config_id);
-- A file is imported into a probe once.
CREATE UNIQUE INDEX sweeps_by_source_file ON sweeps (probe_id, source_sha256)
  WHERE source_sha256 IS NOT NULL;

-- One row per committed point of a sweep (sweep_point.hpp: SweepPoint).
CREATE TABLE sweep_points (
  id INTEGER PRIMARY KEY,
  sweep_id INTEGER NOT NULL REFERENCES sweeps (id) ON DELETE CASCADE,
  point_index INTEGER NOT NULL CHECK (point_index >= 0),
  pass INTEGER NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('grid', 'reference', 'validation')),
  pitch_deg REAL,
  yaw_deg REAL,
  measured_pitch_deg REAL,
  measured_yaw_deg REAL,
  alpha_deg REAL,
  beta_deg REAL,
  dynamic_pa REAL,
  static_abs_pa REAL,
  temperature_k REAL,
  relative_humidity REAL,
  density_kg_m3 REAL,
  speed_m_s REAL,
  mach REAL,
  reynolds REAL,
  settle_s REAL,
  dwell_s REAL,
  started_ns INTEGER NOT NULL,
  finished_ns INTEGER NOT NULL,
  flags INTEGER NOT NULL,           -- traverse::BlockFlag bits (uint32)
  missing_frames INTEGER NOT NULL,  -- uint64 stored as its int64 bit pattern
  UNIQUE (sweep_id, point_index)    -- also the index for loading a sweep by index
) STRICT;

-- Per-channel statistics of a point, one row per role that has data (n > 0 or any value set);
-- an absent row is the default ChannelStatistics (NaN, NaN, NaN, 0, 0).
CREATE TABLE point_channels (
  point_id INTEGER NOT NULL REFERENCES sweep_points (id) ON DELETE CASCADE,
  role TEXT NOT NULL CHECK (role IN ('P1', 'P2', 'P3', 'P4', 'P5', 'total', 'static', 'q',
                                     'supply')),
  mean REAL,
  std REAL,
  sem REAL,
  n INTEGER NOT NULL CHECK (n >= 0),
  rejected INTEGER NOT NULL CHECK (rejected >= 0),
  PRIMARY KEY (point_id, role)
) STRICT, WITHOUT ROWID;

-- The raw converted samples of a point, one BLOB (format in calibration/src/store/raw_codec.hpp:
-- magic, rate, first frame, then per present role its float64 values, little-endian).
CREATE TABLE raw_samples (
  point_id INTEGER PRIMARY KEY REFERENCES sweep_points (id) ON DELETE CASCADE,
  frames INTEGER NOT NULL CHECK (frames >= 0),  -- longest role, for queries without decoding
  data BLOB NOT NULL
) STRICT;

-- Zero readings of a sweep (probe covered, tunnel off), before and after.
CREATE TABLE zero_readings (
  id INTEGER PRIMARY KEY,
  sweep_id INTEGER NOT NULL REFERENCES sweeps (id) ON DELETE CASCADE,
  taken_when TEXT NOT NULL CHECK (taken_when IN ('before', 'after')),
  taken_ns INTEGER NOT NULL,
  created_utc TEXT NOT NULL
) STRICT;
CREATE INDEX zero_readings_by_sweep ON zero_readings (sweep_id, taken_ns);

CREATE TABLE zero_channels (
  zero_id INTEGER NOT NULL REFERENCES zero_readings (id) ON DELETE CASCADE,
  role TEXT NOT NULL CHECK (role IN ('P1', 'P2', 'P3', 'P4', 'P5', 'total', 'static', 'q',
                                     'supply')),
  mean REAL,
  std REAL,
  sem REAL,
  n INTEGER NOT NULL CHECK (n >= 0),
  rejected INTEGER NOT NULL CHECK (rejected >= 0),
  PRIMARY KEY (zero_id, role)
) STRICT, WITHOUT ROWID;

-- Numbered calibration versions per probe. document_json is the complete calibration file
-- (calibration_file.hpp); the other columns are denormalised from it for listing and queries.
CREATE TABLE calibrations (
  id INTEGER PRIMARY KEY,
  probe_id INTEGER NOT NULL REFERENCES probes (id) ON DELETE CASCADE,
  version INTEGER NOT NULL CHECK (version >= 1),
  method TEXT NOT NULL,
  definition TEXT NOT NULL,
  orders_json TEXT NOT NULL,
  validation_json TEXT NOT NULL,
  software TEXT NOT NULL,
  created_utc TEXT NOT NULL,
  document_json TEXT NOT NULL,
  UNIQUE (probe_id, version)
) STRICT;

-- The sweeps a calibration was fitted from. A sweep used by a calibration cannot be deleted on
-- its own (NO ACTION); deleting the probe removes both.
CREATE TABLE calibration_sweeps (
  calibration_id INTEGER NOT NULL REFERENCES calibrations (id) ON DELETE CASCADE,
  sweep_id INTEGER NOT NULL REFERENCES sweeps (id),
  PRIMARY KEY (calibration_id, sweep_id)
) STRICT, WITHOUT ROWID;
CREATE INDEX calibration_sweeps_by_sweep ON calibration_sweeps (sweep_id);

-- Frequency responses of a probe's measurement chain (frequency_response.hpp); the latest
-- (highest id) is the one in use.
CREATE TABLE frequency_responses (
  id INTEGER PRIMARY KEY,
  probe_id INTEGER NOT NULL REFERENCES probes (id) ON DELETE CASCADE,
  natural_frequency_hz REAL,
  damping_ratio REAL,
  delay_s REAL,
  gain REAL,
  natural_frequency_sigma_hz REAL,
  damping_ratio_sigma REAL,
  delay_sigma_s REAL,
  rms_residual REAL,
  samples INTEGER NOT NULL CHECK (samples >= 0),
  source TEXT NOT NULL,
  step_size REAL,
  step_size_sigma REAL,
  gain_sigma REAL,
  bandwidth_hz REAL,
  pressure_column TEXT NOT NULL,  -- FrequencyResponse::column, e.g. "P1[Pa]"
  created_utc TEXT NOT NULL
) STRICT;
CREATE INDEX frequency_responses_by_probe ON frequency_responses (probe_id, id);

-- Reserved for migration 002 (a later issue): per-aircraft bias corrections of a probe's
-- calibration, e.g. aircraft_bias_corrections(id, probe_id -> probes ON DELETE CASCADE,
-- calibration_id -> calibrations, aircraft TEXT, installation / flight-derived offsets of
-- alpha, beta and q, created_utc, UNIQUE(probe_id, aircraft, ...)). It goes in 002_*.sql; this
-- file stays as released.
