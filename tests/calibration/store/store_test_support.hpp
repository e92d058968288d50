// Shared by the probe-store tests: a temporary folder per test, a raw sqlite3 handle for looking
// at (or tampering with) a database behind the store's back, and sample points whose fields all
// differ so a swapped column would show.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <stdlib.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <tuple>

#include "probecal/calibration/probe_store.hpp"

namespace probecal::calibration::store_test {

inline const std::string kPcfDir =
    std::string(PROBECAL_TEST_DATA_DIR) + "/calibration/aeroprobe-nasa-16328";

class TempDir {
 public:
  TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "probecal-store-XXXXXX").string();
    if (::mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A plain sqlite3 connection (no probecal pragmas) for checks and tampering.
class RawDb {
 public:
  explicit RawDb(const std::filesystem::path& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
        SQLITE_OK) {
      ADD_FAILURE() << "cannot open " << path << ": " << sqlite3_errmsg(db_);
    }
    sqlite3_busy_timeout(db_, 5000);
  }
  ~RawDb() { sqlite3_close_v2(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;

  bool Exec(const char* sql) {
    char* message = nullptr;
    const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &message);
    if (rc != SQLITE_OK) ADD_FAILURE() << sql << ": " << (message ? message : "?");
    sqlite3_free(message);
    return rc == SQLITE_OK;
  }
  std::int64_t Integer(const char* sql) {
    sqlite3_stmt* st = nullptr;
    std::int64_t v = -1;
    if (sqlite3_prepare_v2(db_, sql, -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      v = sqlite3_column_int64(st, 0);
    } else {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    }
    sqlite3_finalize(st);
    return v;
  }
  std::string Text(const char* sql) {
    sqlite3_stmt* st = nullptr;
    std::string v;
    if (sqlite3_prepare_v2(db_, sql, -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(st, 0);
      if (t != nullptr) v = reinterpret_cast<const char*>(t);
    } else {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    }
    sqlite3_finalize(st);
    return v;
  }

 private:
  sqlite3* db_ = nullptr;
};

inline ProbeRecord Probe(std::string name, std::string serial = {}) {
  ProbeRecord p;
  p.name = std::move(name);
  p.serial = std::move(serial);
  return p;
}

inline ProbeStore OpenStore(const std::filesystem::path& path) {
  auto store = ProbeStore::Open(path);
  if (!store) {  // every test needs its store: stop here, loudly
    std::fprintf(stderr, "cannot open the store: %s\n", store.error().ToString().c_str());
    std::abort();
  }
  return std::move(*store);
}

// Same value, NaN equal to NaN (SQLite keeps no NaN payload: NULL reads back as quiet NaN).
inline bool SameValue(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

inline void ExpectSameStats(const ChannelStatistics& a, const ChannelStatistics& b, int role) {
  EXPECT_TRUE(SameValue(a.mean, b.mean)) << "role " << role << ": " << a.mean << " " << b.mean;
  EXPECT_TRUE(SameValue(a.std, b.std)) << "role " << role;
  EXPECT_TRUE(SameValue(a.sem, b.sem)) << "role " << role;
  EXPECT_EQ(a.n, b.n) << "role " << role;
  EXPECT_EQ(a.rejected, b.rejected) << "role " << role;
}

inline void ExpectSamePoint(const SweepPoint& a, const SweepPoint& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.pass, b.pass);
  EXPECT_EQ(a.kind, b.kind);
  for (auto [x, y, name] :
       {std::tuple{a.pitch_deg, b.pitch_deg, "pitch_deg"},
        std::tuple{a.yaw_deg, b.yaw_deg, "yaw_deg"},
        std::tuple{a.measured_pitch_deg, b.measured_pitch_deg, "measured_pitch"},
        std::tuple{a.measured_yaw_deg, b.measured_yaw_deg, "measured_yaw"},
        std::tuple{a.alpha_deg, b.alpha_deg, "alpha_deg"},
        std::tuple{a.beta_deg, b.beta_deg, "beta_deg"},
        std::tuple{a.tunnel.dynamic_pa, b.tunnel.dynamic_pa, "q"},
        std::tuple{a.tunnel.static_abs_pa, b.tunnel.static_abs_pa, "ps"},
        std::tuple{a.tunnel.temperature_k, b.tunnel.temperature_k, "T"},
        std::tuple{a.tunnel.relative_humidity, b.tunnel.relative_humidity, "RH"},
        std::tuple{a.tunnel.density_kg_m3, b.tunnel.density_kg_m3, "rho"},
        std::tuple{a.tunnel.speed_m_s, b.tunnel.speed_m_s, "U"},
        std::tuple{a.tunnel.mach, b.tunnel.mach, "M"},
        std::tuple{a.tunnel.reynolds, b.tunnel.reynolds, "Re"},
        std::tuple{a.settle_s, b.settle_s, "settle"}, std::tuple{a.dwell_s, b.dwell_s, "dwell"}}) {
    EXPECT_TRUE(SameValue(x, y)) << name << ": " << x << " vs " << y;
  }
  for (int r = 0; r < traverse::kChannelRoleCount; ++r)
    ExpectSameStats(a.channels[r], b.channels[r], r);
  EXPECT_EQ(a.started_ns, b.started_ns);
  EXPECT_EQ(a.finished_ns, b.finished_ns);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.missing_frames, b.missing_frames);
}

// A point whose every field has a distinct value; P3 and supply absent (defaults), NaN where the
// rig has nothing to say (measured yaw, Reynolds, one std).
inline SweepPoint SamplePoint(int index) {
  SweepPoint p;
  p.index = index;
  p.pass = index % 3;
  p.kind = index % 2 == 0 ? PointKind::kGrid : PointKind::kReference;
  p.pitch_deg = 0.1 + index;
  p.yaw_deg = -20.25 + index;
  p.measured_pitch_deg = 0.1 + index + 1e-4;
  p.measured_yaw_deg = kNaN;
  p.alpha_deg = 1.0 / 3.0 + index;
  p.beta_deg = -2.0 / 7.0;
  for (int r : {0, 1, 3, 4, 5, 6, 7}) {
    p.channels[r].mean = 100.0 * r + 0.123456789012345 + index;
    p.channels[r].std = 0.5 + r;
    p.channels[r].sem = 0.01 * (r + 1);
    p.channels[r].n = 1000 + r;
    p.channels[r].rejected = r;
  }
  p.channels[4].std = kNaN;
  p.tunnel = {612.5, 101325.0, 293.15, 0.45, 1.2041, 31.9, 0.0932, kNaN};
  p.settle_s = 0.75;
  p.dwell_s = 2.0;
  p.started_ns = 1'234'567'890'123LL + index;
  p.finished_ns = 1'234'567'890'999LL + index;
  p.flags = 0x80000005u;
  p.missing_frames = 0xFFFF'FFFF'FFFF'FFF0ull;  // beyond int64: keeps its bits
  return p;
}

inline RawSamples SampleRaw(std::size_t frames) {
  RawSamples raw;
  raw.rate_hz = 500.0;
  raw.first_frame = 0xFEDC'BA98'7654'3210ull;
  for (int r : {0, 1, 2, 3, 4, 7}) {  // total, static and supply absent
    for (std::size_t i = 0; i < frames; ++i) raw.pa[r].push_back(r * 10.0 + i * 1e-3 - 5.0);
  }
  raw.pa[2][1] = kNaN;
  raw.pa[3][0] = -0.0;
  raw.pa[7][2] = std::numeric_limits<double>::denorm_min();
  raw.pa[0][frames - 1] = -std::numeric_limits<double>::infinity();
  return raw;
}

}  // namespace probecal::calibration::store_test
