// Dsa3217Scanner against the simulated module through an in-thread transport (virtual clock):
// the commands it sends, channel selection, frame numbering and device time, gaps within and
// across blocks, garbage, counter and time-field wrap, saturation, CALZ, and the failure paths.
#include "probecal/traverse/dsa3217_scanner.hpp"

#include <gtest/gtest.h>

#include "device_transport.hpp"
#include "probecal/traverse/dsa3217_device.hpp"
#include "probecal/traverse/test_signals.hpp"

namespace probecal::traverse {
namespace {

using std::chrono::milliseconds;
using testing::DeviceTransport;

constexpr const char* kPort = "fake:dsa3217";

struct Rig {
  explicit Rig(Dsa3217DeviceOptions device_options = {}, Dsa3217Options options = {},
               Nanoseconds start = Nanoseconds{0}, std::size_t chunk = 4096) {
    clock = std::make_shared<VirtualClock>(start);
    signals = std::make_shared<TestSignals>(8);
    device = std::make_shared<Dsa3217Device>(signals, device_options);
    auto t = std::make_unique<DeviceTransport>(device, clock, kPort, chunk);
    transport = t.get();
    options.stop_drain = milliseconds(1);
    options.frame_poll = milliseconds(1);
    scanner = std::make_unique<Dsa3217Scanner>(std::move(t), clock, options);
  }
  Status Open(const ScanConfig& config) {
    if (auto ok = scanner->Connect(); !ok) return ok;
    return scanner->Configure(config);
  }
  std::shared_ptr<VirtualClock> clock;
  std::shared_ptr<TestSignals> signals;
  std::shared_ptr<Dsa3217Device> device;
  DeviceTransport* transport = nullptr;
  std::unique_ptr<Dsa3217Scanner> scanner;
};

ScanConfig Config(std::vector<int> channels, double rate, std::size_t block) {
  ScanConfig c;
  c.channels = std::move(channels);
  c.rate_hz = rate;
  c.block_frames = block;
  return c;
}

// The value the module reports: the signal at the frame's microsecond, rounded to float.
double Expected(const TestSignals& s, int channel, double device_time_s) {
  const auto us = std::llround(device_time_s * 1e6);
  if (channel >= s.channels()) return 0.0;
  return static_cast<float>(s.Value(channel, std::chrono::microseconds(us)));
}

TEST(Dsa3217Scanner, ConfiguresTheModuleAndDeliversSelectedChannels) {
  Rig rig;
  ASSERT_TRUE(rig.Open(Config({3, 0, 15}, 100.0, 20)));
  EXPECT_EQ(rig.scanner->version(), "1.23");
  EXPECT_EQ(rig.scanner->module_model(), "3217");
  EXPECT_EQ(rig.device->setting("PERIOD"), "625");  // 1e6 / (16 x 1 x 100)
  EXPECT_EQ(rig.device->setting("AVG"), "1");
  EXPECT_EQ(rig.device->setting("EU"), "1");
  EXPECT_EQ(rig.device->setting("BIN"), "1");
  EXPECT_EQ(rig.device->setting("TIME"), "1");
  EXPECT_EQ(rig.device->setting("UNITSCAN"), "PA");
  EXPECT_EQ(rig.device->setting("FPS"), "0");
  EXPECT_EQ(rig.device->setting("XSCANTRIG"), "0");
  EXPECT_TRUE(rig.device->errors().empty());
  const std::string& sent = rig.transport->written();
  EXPECT_NE(sent.find("VERSION\r\n"), std::string::npos);
  EXPECT_NE(sent.find("LIST I\r\n"), std::string::npos);
  EXPECT_NE(sent.find("SET PERIOD 625\r\n"), std::string::npos);

  const Nanoseconds t0 = rig.clock->Now();
  ASSERT_TRUE(rig.scanner->Start());
  for (int b = 0; b < 3; ++b) {
    auto block = rig.scanner->ReadBlock(milliseconds(500));
    ASSERT_TRUE(block) << block.error().ToString();
    EXPECT_EQ(block->frames, 20U);
    EXPECT_EQ(block->channels, 3U);
    EXPECT_EQ(block->first_frame, 20U * static_cast<std::uint64_t>(b));
    EXPECT_EQ(block->flags, 0U);
    EXPECT_EQ(block->quantity, ScanQuantity::kPressurePa);
    EXPECT_DOUBLE_EQ(block->actual_rate_hz, 100.0);
    EXPECT_GE(block->host_time, t0 + milliseconds(10 * 20 * (b + 1)));
    for (std::size_t f = 0; f < block->frames; ++f) {
      EXPECT_EQ(block->frame_index[f], block->first_frame + f);
      // frame n (1-based) is due at scan start + n x 10 ms
      const double t = ToSeconds(t0) + 0.01 * static_cast<double>(block->frame_index[f] + 1);
      EXPECT_NEAR(block->device_time_s[f], t, 1e-6);
      EXPECT_EQ(block->At(f, 0), Expected(*rig.signals, 3, block->device_time_s[f]));
      EXPECT_EQ(block->At(f, 1), Expected(*rig.signals, 0, block->device_time_s[f]));
      EXPECT_EQ(block->At(f, 2), 0.0);  // channel 15: no signal
    }
  }
  ASSERT_TRUE(rig.scanner->Stop());
  EXPECT_FALSE(rig.device->scanning());
  EXPECT_FALSE(rig.scanner->ReadBlock(milliseconds(10)));  // not scanning
}

TEST(Dsa3217Scanner, ReportsGapsInsideAndAcrossBlocks) {
  Rig rig;
  ASSERT_TRUE(rig.Open(Config({0}, 500.0, 10)));
  rig.device->DropFrame(11);  // frame_index 10: first frame of block 2
  rig.device->DropFrame(25);  // frame_index 24: inside block 3
  rig.device->DropFrame(26);
  ASSERT_TRUE(rig.scanner->Start());
  std::vector<PressureBlock> blocks;
  for (int b = 0; b < 4; ++b) {
    auto block = rig.scanner->ReadBlock(milliseconds(500));
    ASSERT_TRUE(block) << block.error().ToString();
    blocks.push_back(std::move(*block));
  }
  EXPECT_EQ(blocks[0].flags & kBlockGap, 0U);
  EXPECT_EQ(blocks[1].flags & kBlockGap, kBlockGap);
  EXPECT_EQ(blocks[1].missing_frames, 1U);
  EXPECT_EQ(blocks[1].first_frame, 11U);
  EXPECT_EQ(blocks[2].missing_frames, 2U);
  EXPECT_EQ(blocks[2].frame_index[2], 23U);
  EXPECT_EQ(blocks[2].frame_index[3], 26U);
  EXPECT_EQ(blocks[3].flags, 0U);
  EXPECT_EQ(blocks[3].first_frame, 33U);
}

TEST(Dsa3217Scanner, SkipsGarbageWithoutLosingFrames) {
  Rig rig({}, {}, Nanoseconds{0}, 50);  // 50-byte reads: frames and garbage arrive in pieces
  ASSERT_TRUE(rig.Open(Config({1, 2}, 250.0, 40)));
  rig.device->InjectGarbage({0xFF, 0xFE, 0x00, 0x80, 0x1B}, 7);
  rig.device->InjectGarbage({'N', 'O', 'I', 'S', 'E', '\r', '\n'}, 20);
  ASSERT_TRUE(rig.scanner->Start());
  auto block = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_TRUE(block) << block.error().ToString();
  EXPECT_EQ(block->flags, 0U);
  EXPECT_EQ(block->frame_index.back(), 39U);
  const auto& stats = rig.scanner->stats();
  EXPECT_EQ(stats.garbage_runs, 1U);
  EXPECT_EQ(stats.garbage_bytes, 5U);
  EXPECT_EQ(stats.ignored_lines, 1U);  // "NOISE" looks like a line and is not a frame
  ASSERT_TRUE(stats.last_garbage);
  EXPECT_EQ(stats.last_garbage->file, kPort);
  EXPECT_GT(stats.last_garbage->offset, 7 * 112);
  EXPECT_NE(stats.last_garbage->ToString().find("byte"), std::string::npos);
}

TEST(Dsa3217Scanner, UnwrapsFrameCounterAndTimeField) {
  Dsa3217DeviceOptions device_options;
  device_options.first_frame_number = 0xFFFFFFF0U;  // wraps after 16 frames
  Dsa3217Options options;
  options.first_frame_number = 0xFFFFFFF0U;
  // The microsecond time field (32 bits) wraps at 4294.967296 s of device time.
  Rig rig(device_options, options, std::chrono::microseconds(4294967296LL - 30000));
  ASSERT_TRUE(rig.Open(Config({0}, 500.0, 40)));
  ASSERT_TRUE(rig.scanner->Start());
  auto block = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_TRUE(block) << block.error().ToString();
  EXPECT_EQ(block->flags, 0U);
  for (std::size_t f = 0; f < block->frames; ++f) {
    EXPECT_EQ(block->frame_index[f], f);
    if (f > 0) {
      EXPECT_NEAR(block->device_time_s[f] - block->device_time_s[f - 1], 0.002, 1e-9);
    }
  }
  EXPECT_GT(block->device_time_s.back(), 4294.967296);
}

TEST(Dsa3217Scanner, FlagsSaturationAtTheConfiguredRange) {
  Dsa3217Options options;
  options.saturation_limit_pa = 1950.0;  // channel 1 reads 2000 +- 100 Pa
  Rig rig({}, options);
  ASSERT_TRUE(rig.Open(Config({0}, 100.0, 10)));
  ASSERT_TRUE(rig.scanner->Start());
  auto low = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_TRUE(low);
  EXPECT_EQ(low->flags & kBlockSaturated, 0U);  // channel 0: 1000 +- 100 Pa
  ASSERT_TRUE(rig.scanner->Stop());
  ASSERT_TRUE(rig.scanner->Configure(Config({1}, 100.0, 100)));  // 1 s covers the sine's peak
  ASSERT_TRUE(rig.scanner->Start());
  auto high = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_TRUE(high);
  EXPECT_EQ(high->flags & kBlockSaturated, kBlockSaturated);
}

TEST(Dsa3217Scanner, ZeroCalibrationRemovesTheDriftAndWaitsOnTheClock) {
  Dsa3217DeviceOptions device_options;
  device_options.zero_drift_pa[0] = 50.0;
  Rig rig(device_options);
  ASSERT_TRUE(rig.Open(Config({0}, 100.0, 5)));
  ASSERT_TRUE(rig.scanner->Start());
  auto before = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_TRUE(before);
  EXPECT_NEAR(before->At(0, 0) - Expected(*rig.signals, 0, before->device_time_s[0]), 50.0, 1e-3);
  EXPECT_EQ(rig.scanner->ZeroCalibration().error().code, ErrorCode::kInvalidArgument);
  ASSERT_TRUE(rig.scanner->Stop());
  const Nanoseconds t = rig.clock->Now();
  auto zero = rig.scanner->ZeroCalibration();
  ASSERT_TRUE(zero) << zero.error().ToString();
  EXPECT_GE(rig.clock->Now() - t, std::chrono::seconds(15));
  EXPECT_EQ(rig.device->zero_calibrations(), 1U);
  ASSERT_TRUE(rig.scanner->Start());
  auto after = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_TRUE(after);
  EXPECT_NEAR(after->At(0, 0), Expected(*rig.signals, 0, after->device_time_s[0]), 1e-3);
}

TEST(Dsa3217Scanner, ZeroCalibrationFailsWhenTheModuleStaysBusy) {
  Dsa3217DeviceOptions device_options;
  device_options.calz_duration = std::chrono::hours(1);
  Dsa3217Options options;
  options.reply_timeout = milliseconds(100);
  Rig rig(device_options, options);
  ASSERT_TRUE(rig.Open(Config({0}, 100.0, 5)));
  auto zero = rig.scanner->ZeroCalibration();
  ASSERT_FALSE(zero);
  EXPECT_EQ(zero.error().file, kPort);
  EXPECT_NE(zero.error().message.find("CALZ"), std::string::npos);
}

TEST(Dsa3217Scanner, RefusesOtherModelsAndImpossibleConfigurations) {
  Dsa3217DeviceOptions dsa3017;
  dsa3017.model = "3017";
  Rig other(dsa3017);
  auto connected = other.scanner->Connect();
  ASSERT_FALSE(connected);
  EXPECT_EQ(connected.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(connected.error().file, kPort);

  Rig rig;
  EXPECT_FALSE(rig.scanner->Configure(Config({0}, 100.0, 5)));  // not connected
  ASSERT_TRUE(rig.scanner->Connect());
  EXPECT_EQ(rig.scanner->Configure(Config({16}, 100.0, 5)).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(rig.scanner->Configure(Config({0}, 600.0, 5)).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_FALSE(rig.scanner->Start());  // not configured
}

TEST(Dsa3217Scanner, DisconnectAndSilenceEndReadsWithErrorsNamingThePort) {
  Rig rig;
  ASSERT_TRUE(rig.Open(Config({0}, 100.0, 10)));
  ASSERT_TRUE(rig.scanner->Start());
  ASSERT_TRUE(rig.scanner->ReadBlock(milliseconds(500)));
  rig.device->SetResponding(false);
  auto silent = rig.scanner->ReadBlock(milliseconds(50));
  ASSERT_FALSE(silent);
  EXPECT_EQ(silent.error().code, ErrorCode::kIo);
  EXPECT_EQ(silent.error().file, kPort);
  EXPECT_NE(silent.error().message.find("no complete block"), std::string::npos);
  rig.device->SetResponding(true);
  rig.device->Disconnect();
  auto gone = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_FALSE(gone);
  EXPECT_NE(gone.error().message.find("disconnected"), std::string::npos);
}

TEST(Dsa3217Device, SevenThreeWorkedExample) {
  auto clock = std::make_shared<VirtualClock>();
  Dsa3217Device device(std::make_shared<TestSignals>(16));
  const std::string commands =
      "SET BIN 1\r\nSET EU 1\r\nSET TIME 1\r\nSET UNITSCAN PA\r\nSET PERIOD 500\r\n"
      "SET AVG 16\r\nSET FPS 10\r\nSCAN\r\n";
  device.Receive(std::span(reinterpret_cast<const std::uint8_t*>(commands.data()), commands.size()),
                 clock->Now());
  std::vector<std::uint8_t> out;
  device.Poll(clock->Now() + std::chrono::seconds(5), out);
  ASSERT_EQ(out.size(), 10U * 112U);
  EXPECT_FALSE(device.scanning());  // FPS 10 reached
  std::uint32_t previous_time = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    const auto packet = std::span(out).subspan(112 * i, 112);
    EXPECT_EQ(packet[0], 0x07);
    EXPECT_EQ(packet[1], 0x00);
    auto frame = dsa3217::DecodeFrame(packet);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->frame_number, i + 1);
    if (i > 0) {
      EXPECT_EQ(frame->time - previous_time, 128000U);
    }
    previous_time = frame->time;
  }
  EXPECT_TRUE(device.errors().empty());
}

}  // namespace
}  // namespace probecal::traverse
