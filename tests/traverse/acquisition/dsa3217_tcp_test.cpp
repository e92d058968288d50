// Dsa3217Scanner against the simulated module served on loopback TCP, on a virtual clock.
// Project acceptance point 4: 60 s of frames at 500 frames/s (PERIOD 125 us, AVG 1) with no lost
// frame, and a frame dropped by the module detected and reported as a gap.
#include <gtest/gtest.h>

#include "probecal/traverse/dsa3217_device.hpp"
#include "probecal/traverse/dsa3217_scanner.hpp"
#include "probecal/traverse/test_signals.hpp"

namespace probecal::traverse {
namespace {

using std::chrono::milliseconds;

struct Served {
  explicit Served(Nanoseconds start) {
    clock = std::make_shared<VirtualClock>(start);
    signals = std::make_shared<TestSignals>(dsa3217::kChannels);
    device = std::make_shared<Dsa3217Device>(signals);
    auto s = ServeOnTcp(device, clock);
    if (!s) {
      ADD_FAILURE() << s.error().ToString();
      return;
    }
    server = std::move(*s);
    Dsa3217Options options;
    options.frame_poll = milliseconds(20);
    options.stop_drain = milliseconds(20);
    options.reply_timeout = milliseconds(2000);
    scanner = std::make_unique<Dsa3217Scanner>(server->port(), clock, options);
  }
  ~Served() {
    scanner.reset();
    if (server) server->Stop();
  }
  std::shared_ptr<VirtualClock> clock;
  std::shared_ptr<TestSignals> signals;
  std::shared_ptr<Dsa3217Device> device;
  std::unique_ptr<DeviceServer> server;
  std::unique_ptr<Dsa3217Scanner> scanner;
};

ScanConfig AllChannels500Hz() {
  ScanConfig c;
  for (int ch = 0; ch < dsa3217::kChannels; ++ch) c.channels.push_back(ch);
  c.rate_hz = 500.0;
  c.averaging = 1;
  c.block_frames = 500;
  return c;
}

struct RunResult {
  std::vector<int> seen;  // times each frame index arrived
  std::vector<PressureBlock> flagged;
  std::vector<std::size_t> flagged_block_numbers;
  std::size_t value_mismatches = 0;
  std::size_t spacing_errors = 0;
};

// 60 blocks of 500 frames = 60 s at 500 frames/s. Every value is compared with the signal at the
// frame's device time (the module's microsecond time field, unwrapped: the clock starts close
// to its 32-bit wrap at 4294.967296 s).
RunResult Run60Seconds(Served& rig, std::optional<std::uint32_t> dropped_frame_number) {
  RunResult r;
  if (dropped_frame_number) {
    rig.server->WithDevice([&](SimulatedDevice& d) {
      static_cast<Dsa3217Device&>(d).DropFrame(*dropped_frame_number);
    });
  }
  EXPECT_TRUE(rig.scanner->Connect());
  EXPECT_TRUE(rig.scanner->Configure(AllChannels500Hz()));
  const auto timing = rig.scanner->timing();
  EXPECT_TRUE(timing && timing->period_us == 125 && timing->average == 1);
  EXPECT_TRUE(rig.scanner->Start());
  r.seen.assign(30001, 0);
  std::optional<std::uint64_t> previous_index;
  double previous_time = 0.0;
  for (std::size_t b = 0; b < 60; ++b) {
    auto block = rig.scanner->ReadBlock(milliseconds(3000));
    if (!block) {
      ADD_FAILURE() << "block " << b << ": " << block.error().ToString();
      return r;
    }
    EXPECT_EQ(block->frames, 500U);
    EXPECT_DOUBLE_EQ(block->actual_rate_hz, 500.0);
    for (std::size_t f = 0; f < block->frames; ++f) {
      const std::uint64_t index = block->frame_index[f];
      if (index < r.seen.size()) ++r.seen[index];
      const double t = block->device_time_s[f];
      // Device time advances 2 ms per frame number, across the time field's wrap too.
      if (previous_index && std::abs(t - previous_time -
                                     0.002 * static_cast<double>(index - *previous_index)) > 1e-7) {
        ++r.spacing_errors;
      }
      previous_index = index;
      previous_time = t;
      const auto at = std::chrono::microseconds(std::llround(t * 1e6));
      for (int c = 0; c < dsa3217::kChannels; ++c) {
        const auto expected = static_cast<float>(rig.signals->Value(c, at));
        if (block->At(f, static_cast<std::size_t>(c)) != expected) ++r.value_mismatches;
      }
    }
    if (block->flags != 0) {
      r.flagged_block_numbers.push_back(b);
      r.flagged.push_back(std::move(*block));
    }
  }
  EXPECT_TRUE(rig.scanner->Stop());
  return r;
}

constexpr Nanoseconds kStartNearWrap = std::chrono::seconds(4270);

TEST(Dsa3217Acceptance, SixtySecondsAt500FramesPerSecondWithoutLoss) {
  Served rig(kStartNearWrap);
  ASSERT_TRUE(rig.server);
  const RunResult r = Run60Seconds(rig, std::nullopt);
  for (std::size_t i = 0; i < 30000; ++i) {
    ASSERT_EQ(r.seen[i], 1) << "frame index " << i;
  }
  EXPECT_TRUE(r.flagged.empty());
  EXPECT_EQ(r.value_mismatches, 0U);
  EXPECT_EQ(r.spacing_errors, 0U);
  EXPECT_EQ(rig.scanner->stats().garbage_runs, 0U);
  rig.server->WithDevice(
      [](SimulatedDevice& d) { EXPECT_FALSE(static_cast<Dsa3217Device&>(d).scanning()); });
}

TEST(Dsa3217Acceptance, DroppedFrameIsReportedAsAGap) {
  Served rig(kStartNearWrap);
  ASSERT_TRUE(rig.server);
  // Module frame numbers start at 1, so frame number 12346 is frame_index 12345, in block 24
  // (indices 12000..12499).
  const RunResult r = Run60Seconds(rig, 12346U);
  for (std::size_t i = 0; i < 30001; ++i) {
    ASSERT_EQ(r.seen[i], i == 12345 ? 0 : 1) << "frame index " << i;
  }
  ASSERT_EQ(r.flagged.size(), 1U);
  EXPECT_EQ(r.flagged_block_numbers[0], 24U);
  EXPECT_EQ(r.flagged[0].flags, static_cast<std::uint32_t>(kBlockGap));
  EXPECT_EQ(r.flagged[0].missing_frames, 1U);
  EXPECT_EQ(r.flagged[0].first_frame, 12000U);
  EXPECT_EQ(r.value_mismatches, 0U);
}

TEST(Dsa3217Tcp, ZeroCalibrationAndDisconnectOverTcp) {
  Served rig(Nanoseconds{0});
  ASSERT_TRUE(rig.server);
  ASSERT_TRUE(rig.scanner->Connect());
  EXPECT_EQ(rig.scanner->module_model(), "3217");
  ASSERT_TRUE(rig.scanner->ZeroCalibration());
  EXPECT_GE(rig.clock->Now(), std::chrono::seconds(15));
  ScanConfig c = AllChannels500Hz();
  c.channels = {5};
  c.rate_hz = 50.0;
  c.block_frames = 25;
  ASSERT_TRUE(rig.scanner->Configure(c));
  ASSERT_TRUE(rig.scanner->Start());
  auto block = rig.scanner->ReadBlock(milliseconds(2000));
  ASSERT_TRUE(block) << block.error().ToString();
  EXPECT_EQ(block->frames, 25U);
  rig.server->WithDevice([](SimulatedDevice& d) { static_cast<Dsa3217Device&>(d).Disconnect(); });
  Result<PressureBlock> gone = rig.scanner->ReadBlock(milliseconds(2000));
  for (int i = 0; i < 10 && gone; ++i) gone = rig.scanner->ReadBlock(milliseconds(2000));
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.error().code, ErrorCode::kIo);
  EXPECT_EQ(gone.error().file, rig.server->port());
}

}  // namespace
}  // namespace probecal::traverse
