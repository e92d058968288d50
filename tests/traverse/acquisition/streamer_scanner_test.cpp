// StreamerScanner against the simulated DAQ, through an in-thread transport and over a real
// pseudo-terminal, on a virtual clock: configuration exchange, values and device time, gaps from
// sequence numbers, bad CRCs, quantity from the payload type, saturation, refusals and faults.
#include "probecal/traverse/streamer_scanner.hpp"

#include <gtest/gtest.h>

#include "device_transport.hpp"
#include "probecal/traverse/streamer_device.hpp"
#include "probecal/traverse/test_signals.hpp"

namespace probecal::traverse {
namespace {

using std::chrono::milliseconds;
using testing::DeviceTransport;

constexpr const char* kPort = "fake:streamer";

struct Rig {
  explicit Rig(StreamerDeviceOptions device_options = {}, StreamerOptions options = {},
               std::size_t chunk = 4096) {
    clock = std::make_shared<VirtualClock>(std::chrono::seconds(100));
    signals = std::make_shared<TestSignals>(8);
    device = std::make_shared<StreamerDevice>(signals, device_options);
    auto t = std::make_unique<DeviceTransport>(device, clock, kPort, chunk);
    transport = t.get();
    options.frame_poll = milliseconds(1);
    scanner = std::make_unique<StreamerScanner>(std::move(t), clock, options);
  }
  std::shared_ptr<VirtualClock> clock;
  std::shared_ptr<TestSignals> signals;
  std::shared_ptr<StreamerDevice> device;
  DeviceTransport* transport = nullptr;
  std::unique_ptr<StreamerScanner> scanner;
};

ScanConfig Config(std::vector<int> channels, double rate, std::size_t block) {
  ScanConfig c;
  c.channels = std::move(channels);
  c.rate_hz = rate;
  c.block_frames = block;
  return c;
}

double Expected(const TestSignals& s, int channel, double device_time_s) {
  return static_cast<float>(
      s.Value(channel, std::chrono::microseconds(std::llround(device_time_s * 1e6))));
}

TEST(StreamerScanner, ConfiguresAndDeliversFramesInOrder) {
  Rig rig;
  ASSERT_TRUE(rig.scanner->Connect());
  EXPECT_EQ(rig.scanner->identity().model, "probecal-sim");
  EXPECT_EQ(rig.scanner->identity().channels, 8);
  ASSERT_TRUE(rig.scanner->Configure(Config({6, 1}, 300.0, 30)));
  EXPECT_EQ(rig.device->period_us(), 3333);  // whole microseconds
  EXPECT_DOUBLE_EQ(rig.scanner->actual_rate_hz(), 1e6 / 3333.0);
  EXPECT_EQ(rig.device->selected(), (std::vector<int>{6, 1}));
  EXPECT_NE(rig.transport->written().find("CHANNELS 6,1\n"), std::string::npos);
  const Nanoseconds t0 = rig.clock->Now();
  ASSERT_TRUE(rig.scanner->Start());
  for (std::uint64_t b = 0; b < 3; ++b) {
    auto block = rig.scanner->ReadBlock(milliseconds(500));
    ASSERT_TRUE(block) << block.error().ToString();
    EXPECT_EQ(block->first_frame, 30 * b);
    EXPECT_EQ(block->channels, 2U);
    EXPECT_EQ(block->flags, 0U);
    EXPECT_EQ(block->quantity, ScanQuantity::kPressurePa);
    EXPECT_DOUBLE_EQ(block->actual_rate_hz, 1e6 / 3333.0);
    for (std::size_t f = 0; f < block->frames; ++f) {
      EXPECT_EQ(block->frame_index[f], 30 * b + f);
      const double t = ToSeconds(t0) + 3333e-6 * static_cast<double>(block->frame_index[f] + 1);
      EXPECT_NEAR(block->device_time_s[f], t, 1e-9);
      EXPECT_EQ(block->At(f, 0), Expected(*rig.signals, 6, t));
      EXPECT_EQ(block->At(f, 1), Expected(*rig.signals, 1, t));
    }
  }
  ASSERT_TRUE(rig.scanner->Stop());
  EXPECT_FALSE(rig.device->streaming());
  EXPECT_EQ(rig.scanner->ZeroCalibration().error().code, ErrorCode::kUnsupported);
}

TEST(StreamerScanner, GapsFromSequenceNumbersAndBadCrcs) {
  Rig rig({}, {}, 37);  // odd read sizes cut frames anywhere
  ASSERT_TRUE(rig.scanner->Connect());
  ASSERT_TRUE(rig.scanner->Configure(Config({0, 1, 2}, 1000.0, 20)));
  rig.device->DropFrame(20);   // first frame of block 2
  rig.device->CorruptCrc(45);  // inside block 3
  rig.device->InjectGarbage({0x00, 0xA5, 0xEE, '\r', 'x'}, 50);
  ASSERT_TRUE(rig.scanner->Start());
  std::vector<PressureBlock> blocks;
  for (int b = 0; b < 4; ++b) {
    auto block = rig.scanner->ReadBlock(milliseconds(500));
    ASSERT_TRUE(block) << block.error().ToString();
    blocks.push_back(std::move(*block));
  }
  EXPECT_EQ(blocks[0].flags, 0U);
  EXPECT_EQ(blocks[1].flags, static_cast<std::uint32_t>(kBlockGap));
  EXPECT_EQ(blocks[1].missing_frames, 1U);
  EXPECT_EQ(blocks[1].first_frame, 21U);
  EXPECT_EQ(blocks[2].missing_frames, 1U);  // the bad-CRC frame is lost, not misread
  EXPECT_EQ(blocks[3].flags, 0U);
  EXPECT_EQ(rig.scanner->stats().crc_errors, 1U);
  EXPECT_GE(rig.scanner->stats().garbage_bytes, 3U);
  ASSERT_TRUE(rig.scanner->stats().last_error);
  EXPECT_EQ(rig.scanner->stats().last_error->file, kPort);
}

TEST(StreamerScanner, QuantityFromPayloadTypeAndSaturation) {
  StreamerDeviceOptions counts;
  counts.payload = streamer::PayloadType::kCountsI32;
  StreamerOptions options;
  options.saturation_limit = 3050.0;  // channel 2 reads 3000 +- 100 counts
  Rig rig(counts, options);
  ASSERT_TRUE(rig.scanner->Connect());
  ASSERT_TRUE(rig.scanner->Configure(Config({2}, 100.0, 100)));
  ASSERT_TRUE(rig.scanner->Start());
  auto block = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_TRUE(block) << block.error().ToString();
  EXPECT_EQ(block->quantity, ScanQuantity::kCounts);
  EXPECT_EQ(block->flags, static_cast<std::uint32_t>(kBlockSaturated));
  EXPECT_EQ(block->At(0, 0), std::round(block->At(0, 0)));  // whole counts
  ASSERT_TRUE(rig.scanner->Stop());
  ASSERT_TRUE(rig.scanner->Configure(Config({0}, 100.0, 100)));  // 1000 +- 100
  ASSERT_TRUE(rig.scanner->Start());
  auto low = rig.scanner->ReadBlock(milliseconds(500));
  ASSERT_TRUE(low);
  EXPECT_EQ(low->flags, 0U);
}

TEST(StreamerScanner, RefusalsAndFaults) {
  StreamerOptions options;
  options.reply_timeout = milliseconds(50);
  Rig rig({}, options);
  ASSERT_TRUE(rig.scanner->Connect());
  EXPECT_EQ(rig.scanner->Configure(Config({8}, 100.0, 10)).error().code,
            ErrorCode::kInvalidArgument);  // the device has channels 0..7
  EXPECT_EQ(rig.scanner->Configure(Config({0}, 5000.0, 10)).error().code,
            ErrorCode::kInvalidArgument);  // above max_rate_hz
  ScanConfig averaged = Config({0}, 100.0, 10);
  averaged.averaging = 4;
  EXPECT_EQ(rig.scanner->Configure(averaged).error().code, ErrorCode::kUnsupported);
  ASSERT_TRUE(rig.scanner->Configure(Config({0}, 100.0, 10)));
  ASSERT_TRUE(rig.scanner->Start());
  ASSERT_TRUE(rig.scanner->ReadBlock(milliseconds(500)));
  rig.device->SetResponding(false);
  auto silent = rig.scanner->ReadBlock(milliseconds(30));
  ASSERT_FALSE(silent);
  EXPECT_EQ(silent.error().file, kPort);
  EXPECT_FALSE(rig.scanner->Stop());  // no OK to STOP
  rig.device->SetResponding(true);
  rig.device->Disconnect();
  auto gone = rig.scanner->Connect();
  ASSERT_FALSE(gone);
  EXPECT_NE(gone.error().message.find("disconnected"), std::string::npos);
}

TEST(StreamerScanner, DeviceRefusalReachesTheCaller) {
  // Two hosts on one device: while the first streams, the device answers the second's RATE with
  // "ERR busy: STOP first", and that text reaches the caller.
  Rig rig;
  StreamerScanner second(std::make_unique<DeviceTransport>(rig.device, rig.clock, "fake:second"),
                         rig.clock);
  ASSERT_TRUE(rig.scanner->Connect());
  ASSERT_TRUE(rig.scanner->Configure(Config({0}, 100.0, 10)));
  ASSERT_TRUE(second.Connect());
  ASSERT_TRUE(rig.scanner->Start());
  auto refused = second.Configure(Config({1}, 200.0, 10));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().file, "fake:second");
  EXPECT_NE(refused.error().message.find("'RATE 200' refused: ERR busy"), std::string::npos)
      << refused.error().message;
  EXPECT_EQ(rig.device->period_us(), 10000);  // unchanged
}

TEST(StreamerPty, StreamsOverAPseudoTerminal) {
  auto clock = std::make_shared<VirtualClock>();
  auto signals = std::make_shared<TestSignals>(5);
  auto device = std::make_shared<StreamerDevice>(signals);
  auto server = ServeOnPty(device, clock);
  ASSERT_TRUE(server) << server.error().ToString();
  EXPECT_TRUE((*server)->port().starts_with("tty:"));
  StreamerOptions options;
  options.frame_poll = milliseconds(20);
  options.reply_timeout = milliseconds(2000);
  StreamerScanner scanner((*server)->port(), clock, options);
  ASSERT_TRUE(scanner.Connect()) << scanner.Connect().error().ToString();
  ASSERT_TRUE(scanner.Configure(Config({0, 1, 2, 3, 4}, 500.0, 250)));
  (*server)->WithDevice([](SimulatedDevice& d) { static_cast<StreamerDevice&>(d).DropFrame(777); });
  ASSERT_TRUE(scanner.Start());
  std::size_t frames = 0;
  std::uint64_t missing = 0;
  std::size_t mismatches = 0;
  for (int b = 0; b < 20; ++b) {  // 5000 frames, 10 s of device time
    auto block = scanner.ReadBlock(milliseconds(3000));
    ASSERT_TRUE(block) << "block " << b << ": " << block.error().ToString();
    frames += block->frames;
    missing += block->missing_frames;
    if (b == 3) {  // frame 777 is in frames 750..999
      EXPECT_EQ(block->flags, static_cast<std::uint32_t>(kBlockGap));
    }
    for (std::size_t f = 0; f < block->frames; ++f) {
      for (int c = 0; c < 5; ++c) {
        if (block->At(f, static_cast<std::size_t>(c)) !=
            Expected(*signals, c, block->device_time_s[f])) {
          ++mismatches;
        }
      }
    }
  }
  EXPECT_EQ(frames, 5000U);
  EXPECT_EQ(missing, 1U);
  EXPECT_EQ(mismatches, 0U);
  EXPECT_EQ(scanner.stats().crc_errors, 0U);
  ASSERT_TRUE(scanner.Stop());
  (*server)->Stop();
}

}  // namespace
}  // namespace probecal::traverse
