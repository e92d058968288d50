// Importing an Aeroprobe PCF file as a completed sweep: every row becomes a point (calibration
// rows as grid points, then validation rows), values as the file gives them, the header in the
// conditions, and a repeated import of the same file refused without writing anything.
#include "probecal/calibration/pcf_import.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "probecal/core/file_io.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/units.hpp"
#include "store_test_support.hpp"

namespace probecal::calibration {
namespace {

using store_test::OpenStore;
using store_test::RawDb;
using store_test::TempDir;
using traverse::ChannelRole;

const std::string kFile = store_test::kPcfDir + "/16328-11/16328-11_M150.csv";

const ChannelStatistics& Role(const SweepPoint& p, ChannelRole role) {
  return p.channels[static_cast<int>(role)];
}

TEST(PcfImport, DescribeSourceFileHashesLikeSha256sum) {
  auto source = DescribeSourceFile(kFile);
  ASSERT_TRUE(source) << source.error().ToString();
  EXPECT_EQ(source->path, kFile);
  EXPECT_EQ(source->bytes, 61264U);
  EXPECT_EQ(source->sha256, "8170719dbdd871d87a5cd0c564eb4ccf3224de344827daaddb2a4cdcd0bbb056");

  TempDir dir;
  const std::pair<std::string, std::string> vectors[] = {
      {"", "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"},
      {"abc", "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"},
      // 56 bytes: the length no longer fits the first padding block.
      {"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq",
       "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"}};
  for (const auto& [text, sha] : vectors) {
    ASSERT_TRUE(WriteFileAtomically(dir.path() / "v", text));
    auto d = DescribeSourceFile(dir.path() / "v");
    ASSERT_TRUE(d);
    EXPECT_EQ(d->sha256, sha) << "'" << text << "'";
  }
  EXPECT_FALSE(DescribeSourceFile(dir.path() / "missing"));
}

TEST(PcfImport, StoresEveryRowAsACompletedSweep) {
  auto pcf = ReadPcfFile(kFile);
  ASSERT_TRUE(pcf) << pcf.error().ToString();
  ASSERT_EQ(pcf->calibration.size(), 490U);
  ASSERT_EQ(pcf->validation.size(), 95U);
  auto source = DescribeSourceFile(kFile);
  ASSERT_TRUE(source);
  TempDir dir;
  ProbeStore store = OpenStore(dir.path() / "library.db");
  auto kirk = store.AddProbe(store_test::Probe("Kirk", "16328-11"));
  ASSERT_TRUE(kirk);

  auto sweep = ImportPcfAsSweep(store, kirk->id, *pcf, *source);
  ASSERT_TRUE(sweep) << sweep.error().ToString();
  EXPECT_EQ(sweep->status, SweepStatus::kComplete);
  EXPECT_EQ(sweep->source, "pcf:" + kFile);
  EXPECT_EQ(sweep->source_sha256, source->sha256);
  EXPECT_EQ(sweep->planned_points, 585);
  auto stored = store.GetSweep(sweep->id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->status, SweepStatus::kComplete);
  EXPECT_EQ(stored->source, sweep->source);

  const auto conditions = nlohmann::json::parse(stored->conditions_json);
  EXPECT_EQ(conditions["pcf"]["serial"], "16328-11");
  EXPECT_DOUBLE_EQ(conditions["pcf"]["mach_nominal"].get<double>(), 0.15);
  EXPECT_EQ(conditions["pcf"]["facility"], "APL");
  EXPECT_EQ(conditions["pcf"]["ports"], 6);
  EXPECT_EQ(conditions["pcf"]["date"], pcf->date);
  EXPECT_EQ(conditions["source"]["sha256"], source->sha256);

  auto points = store.LoadPoints(sweep->id);
  ASSERT_TRUE(points) << points.error().ToString();
  ASSERT_EQ(points->size(), 585U);
  for (std::size_t i = 0; i < points->size(); ++i) {
    const SweepPoint& p = (*points)[i];
    ASSERT_EQ(p.index, static_cast<int>(i));
    const bool validation = i >= 490;
    EXPECT_EQ(p.kind, validation ? PointKind::kValidation : PointKind::kGrid) << i;
    const PcfPoint& row = validation ? pcf->validation[i - 490] : pcf->calibration[i];
    const FlowAngles a = FlowAnglesFromConeRoll(
        ConeRoll{units::DegToRad(row.cone_deg), units::DegToRad(row.roll_deg)});
    EXPECT_EQ(p.alpha_deg, units::RadToDeg(a.alpha_rad)) << i;
    EXPECT_EQ(p.beta_deg, units::RadToDeg(a.beta_rad)) << i;
    EXPECT_TRUE(std::isnan(p.pitch_deg) && std::isnan(p.yaw_deg)) << i;
    for (int k = 0; k < 5; ++k) {
      const ChannelStatistics& c = p.channels[k];
      EXPECT_EQ(c.mean, row.port_pa[k]) << i << " P" << k + 1;
      EXPECT_EQ(c.n, 1);
      EXPECT_TRUE(std::isnan(c.std) && std::isnan(c.sem));
    }
    EXPECT_EQ(Role(p, ChannelRole::kTotal).mean, row.total_pa) << i;
    EXPECT_EQ(Role(p, ChannelRole::kStatic).mean, 0.0) << i;
    EXPECT_EQ(Role(p, ChannelRole::kDynamic).mean, row.total_pa) << i;
    EXPECT_EQ(Role(p, ChannelRole::kSupply).n, 0) << i;
    EXPECT_EQ(p.tunnel.static_abs_pa, row.static_abs_pa) << i;
    EXPECT_EQ(p.tunnel.temperature_k, row.temperature_k) << i;
    EXPECT_EQ(p.tunnel.dynamic_pa, row.total_pa) << i;
  }
  // The first row of the file: Theta 0, Phi 0, P1 11.10870 Torr.
  EXPECT_EQ((*points)[0].alpha_deg, 0.0);
  EXPECT_NEAR((*points)[0].channels[0].mean, 11.10870 * units::kPascalPerTorr, 1e-9);
  auto integrity = store.IntegrityCheck();
  ASSERT_TRUE(integrity);
  EXPECT_EQ(*integrity, "ok");
}

TEST(PcfImport, SecondImportOfTheSameFileIsRefused) {
  auto pcf = ReadPcfFile(kFile);
  auto source = DescribeSourceFile(kFile);
  ASSERT_TRUE(pcf && source);
  TempDir dir;
  const auto path = dir.path() / "library.db";
  ProbeStore store = OpenStore(path);
  auto kirk = store.AddProbe(store_test::Probe("Kirk"));
  auto spock = store.AddProbe(store_test::Probe("Spock"));
  ASSERT_TRUE(kirk && spock);
  auto first = ImportPcfAsSweep(store, kirk->id, *pcf, *source);
  ASSERT_TRUE(first) << first.error().ToString();

  SourceFile moved = *source;  // same bytes under another name: still the same file
  moved.path = "/elsewhere/copy.csv";
  auto again = ImportPcfAsSweep(store, kirk->id, *pcf, moved);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, ErrorCode::kInvalidArgument);
  const std::string message = again.error().ToString();
  EXPECT_NE(
      message.find("already imported into probe 'Kirk' as sweep " + std::to_string(first->id)),
      std::string::npos)
      << message;
  EXPECT_NE(message.find("/elsewhere/copy.csv"), std::string::npos) << message;
  auto sweeps = store.ListSweeps(kirk->id);
  ASSERT_TRUE(sweeps);
  EXPECT_EQ(sweeps->size(), 1U);
  RawDb db(path);
  EXPECT_EQ(db.Integer("SELECT count(*) FROM sweep_points"), 585);

  // The same file may describe another probe's library entry (e.g. a renamed probe).
  auto other = ImportPcfAsSweep(store, spock->id, *pcf, *source);
  EXPECT_TRUE(other) << other.error().ToString();
}

TEST(PcfImport, RefusesWhatItCannotStoreAndWritesNothing) {
  auto pcf = ReadPcfFile(kFile);
  auto source = DescribeSourceFile(kFile);
  ASSERT_TRUE(pcf && source);
  TempDir dir;
  const auto path = dir.path() / "library.db";
  ProbeStore store = OpenStore(path);
  auto kirk = store.AddProbe(store_test::Probe("Kirk"));
  ASSERT_TRUE(kirk);

  EXPECT_FALSE(ImportPcfAsSweep(store, kirk->id + 7, *pcf, *source));  // no such probe
  SourceFile unknown = *source;
  unknown.sha256.clear();
  auto no_hash = ImportPcfAsSweep(store, kirk->id, *pcf, unknown);
  ASSERT_FALSE(no_hash);
  EXPECT_NE(no_hash.error().message.find("sha256"), std::string::npos);
  PcfFile three_holes = *pcf;
  three_holes.ports = 3;
  EXPECT_FALSE(ImportPcfAsSweep(store, kirk->id, three_holes, *source));
  RawDb db(path);
  EXPECT_EQ(db.Integer("SELECT count(*) FROM sweeps"), 0);
  EXPECT_EQ(db.Integer("SELECT count(*) FROM sweep_points"), 0);
}

}  // namespace
}  // namespace probecal::calibration
