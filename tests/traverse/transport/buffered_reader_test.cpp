// BufferedReader on a scripted in-memory Transport: framing, split arrival, bytes kept after a
// terminator, length limits and error propagation, without any I/O or real waiting (every
// timeout here is 0 ms, so "nothing more arrives" is decided at once).
#include <gtest/gtest.h>

#include <deque>
#include <string>
#include <variant>

#include "echo_device.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse {
namespace {

using transport_test::Bytes;
using transport_test::Text;

// Each Read hands out (part of) the next scripted chunk, or the next scripted error; with the
// script empty it reports "time ran out" (0 bytes).
class ScriptedTransport final : public Transport {
 public:
  void Push(std::string_view chunk) { script_.emplace_back(std::string(chunk)); }
  void PushError(Error e) { script_.emplace_back(std::move(e)); }

  Status Write(std::span<const std::uint8_t>, Milliseconds) override { return {}; }
  Result<std::size_t> Read(std::span<std::uint8_t> buffer, Milliseconds) override {
    ++reads;
    if (script_.empty()) return std::size_t{0};
    if (auto* e = std::get_if<Error>(&script_.front())) {
      Error error = *e;
      script_.pop_front();
      return std::unexpected(error);
    }
    auto& chunk = std::get<std::string>(script_.front());
    const std::size_t n = std::min(chunk.size(), buffer.size());
    std::copy_n(chunk.begin(), n, buffer.begin());
    chunk.erase(0, n);
    if (chunk.empty()) script_.pop_front();
    return n;
  }
  void DiscardInput() override { ++discards; }
  void Close() override {}
  [[nodiscard]] const std::string& port() const override { return port_; }

  int reads = 0;
  int discards = 0;

 private:
  std::string port_ = "tty:/dev/pts/99";
  std::deque<std::variant<std::string, Error>> script_;
};

constexpr Milliseconds kNow{0};

TEST(BufferedReader, ReadUntilReturnsTheLineWithoutTerminator) {
  ScriptedTransport t;
  t.Push("OK\r");
  BufferedReader reader(t);
  auto line = reader.ReadUntil("\r", kNow);
  ASSERT_TRUE(line) << line.error().ToString();
  EXPECT_EQ(*line, "OK");
}

TEST(BufferedReader, SplitArrivalIsJoined) {
  ScriptedTransport t;
  t.Push("12");
  t.Push("3");
  t.Push("4\r");
  BufferedReader reader(t);
  auto line = reader.ReadUntil("\r", Milliseconds{1000});
  ASSERT_TRUE(line) << line.error().ToString();
  EXPECT_EQ(*line, "1234");
  EXPECT_EQ(t.reads, 3);
}

TEST(BufferedReader, BytesAfterTheTerminatorAreKeptForTheNextCall) {
  ScriptedTransport t;
  t.Push("X\rY\nZ");
  BufferedReader reader(t);
  EXPECT_EQ(reader.ReadUntil("\r\n", kNow).value(), "X");
  EXPECT_EQ(reader.ReadUntil("\r\n", kNow).value(), "Y");
  EXPECT_EQ(t.reads, 1);  // "Y" came from the buffer
  auto partial = reader.ReadUntil("\r\n", kNow);
  ASSERT_FALSE(partial);
  EXPECT_EQ(partial.error().code, ErrorCode::kIo);
  EXPECT_EQ(partial.error().file, "tty:/dev/pts/99");
  EXPECT_EQ(partial.error().message, "no complete reply within 0 ms (1 bytes without terminator)");
  t.Push("\n");
  EXPECT_EQ(reader.ReadUntil("\r\n", kNow).value(), "Z");  // the partial reply was kept
}

TEST(BufferedReader, TimeoutNamesThePort) {
  ScriptedTransport t;
  BufferedReader reader(t);
  auto line = reader.ReadUntil("\r", kNow);
  ASSERT_FALSE(line);
  EXPECT_EQ(line.error().ToString(), "tty:/dev/pts/99: no reply within 0 ms");
}

TEST(BufferedReader, OverlongReplyIsAnErrorAndDropped) {
  ScriptedTransport t;
  t.Push(std::string(300, 'x'));
  BufferedReader reader(t);
  auto line = reader.ReadUntil("\r", Milliseconds{1000}, 256);
  ASSERT_FALSE(line);
  EXPECT_EQ(line.error().message, "reply longer than 256 bytes without terminator");
  t.Push("ok\r");
  EXPECT_EQ(reader.ReadUntil("\r", kNow).value(), "ok");
}

TEST(BufferedReader, LengthLimitCountsBytesBeforeTheTerminator) {
  ScriptedTransport t;
  t.Push(std::string(8, 'a') + "\r" + std::string(9, 'b') + "\r");
  BufferedReader reader(t);
  EXPECT_EQ(reader.ReadUntil("\r", kNow, 8).value(), std::string(8, 'a'));
  auto too_long = reader.ReadUntil("\r", kNow, 8);
  ASSERT_FALSE(too_long);
  EXPECT_EQ(too_long.error().message, "reply longer than 8 bytes without terminator");
}

TEST(BufferedReader, TransportErrorsPassThroughUnchanged) {
  ScriptedTransport t;
  t.Push("par");
  t.PushError(Error{ErrorCode::kIo, "disconnected (end of stream)", "tcp:127.0.0.1:5", 0, -1});
  BufferedReader reader(t);
  auto line = reader.ReadUntil("\n", Milliseconds{1000});
  ASSERT_FALSE(line);
  EXPECT_EQ(line.error().ToString(), "tcp:127.0.0.1:5: disconnected (end of stream)");
}

TEST(BufferedReader, EmptyTerminatorSetIsInvalid) {
  ScriptedTransport t;
  BufferedReader reader(t);
  auto line = reader.ReadUntil("", kNow);
  ASSERT_FALSE(line);
  EXPECT_EQ(line.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(t.reads, 0);
}

TEST(BufferedReader, ReadExactlyTakesFramesAndKeepsTheRest) {
  ScriptedTransport t;
  t.Push("AB");
  t.Push("CDE");
  BufferedReader reader(t);
  EXPECT_EQ(Text(reader.ReadExactly(4, kNow).value()), "ABCD");
  EXPECT_EQ(Text(reader.ReadExactly(1, kNow).value()), "E");
  EXPECT_TRUE(reader.ReadExactly(0, kNow).value().empty());
  auto none = reader.ReadExactly(2, kNow);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().ToString(), "tty:/dev/pts/99: no reply within 0 ms");
  t.Push("F");
  auto short_frame = reader.ReadExactly(2, kNow);
  ASSERT_FALSE(short_frame);
  EXPECT_EQ(short_frame.error().message, "only 1 of 2 bytes within 0 ms");
  t.Push("G");
  EXPECT_EQ(Text(reader.ReadExactly(2, kNow).value()), "FG");
}

TEST(BufferedReader, ReadAvailableDrainsWhatIsThere) {
  ScriptedTransport t;
  BufferedReader reader(t);
  auto nothing = reader.ReadAvailable(kNow);
  ASSERT_TRUE(nothing);
  EXPECT_TRUE(nothing->empty());
  t.Push("ab");
  t.Push("cd");
  EXPECT_EQ(Text(reader.ReadAvailable(kNow).value()), "abcd");
  // Bytes received before a disconnect are handed out first; the next call reports it.
  t.Push("ef");
  t.PushError(Error{ErrorCode::kIo, "disconnected (hang-up)", "tty:/dev/pts/99", 0, -1});
  EXPECT_EQ(Text(reader.ReadAvailable(kNow).value()), "ef");
  t.PushError(Error{ErrorCode::kIo, "disconnected (hang-up)", "tty:/dev/pts/99", 0, -1});
  auto gone = reader.ReadAvailable(kNow);
  ASSERT_FALSE(gone);
  EXPECT_NE(gone.error().message.find("disconnected"), std::string::npos);
}

TEST(BufferedReader, ReadAvailableReturnsBufferedBytesLeftByReadUntil) {
  ScriptedTransport t;
  t.Push("A\rrest");
  BufferedReader reader(t);
  EXPECT_EQ(reader.ReadUntil("\r", kNow).value(), "A");
  EXPECT_EQ(Text(reader.ReadAvailable(kNow).value()), "rest");
}

TEST(BufferedReader, DiscardDropsBufferAndTransportInput) {
  ScriptedTransport t;
  t.Push("A\rstale");
  BufferedReader reader(t);
  EXPECT_EQ(reader.ReadUntil("\r", kNow).value(), "A");
  reader.Discard();
  EXPECT_EQ(t.discards, 1);
  t.Push("fresh\r");
  EXPECT_EQ(reader.ReadUntil("\r", kNow).value(), "fresh");
  EXPECT_EQ(&reader.transport(), &t);
}

}  // namespace
}  // namespace probecal::traverse
