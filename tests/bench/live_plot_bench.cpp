// Issue #8 acceptance 3, a bench command: live plotting of 6 channels at 1 kHz through the real
// path of the GUI: a producer thread makes the samples in real time and hands them over as
// queued signals in scanner-sized blocks (as RigController does); the LiveTracePlot appends them
// on the UI thread and redraws from its 30 Hz timer. Prints the samples sent and received, what
// the graphs hold (nothing dropped: in window + expired = received), and the UI thread's frame
// times (append + redraw), plus the longest gap of the event loop.
//   probecal_live_plot_bench [--seconds S] [--rate HZ] [--block N] [--width W] [--height H]
// Runs on the offscreen platform unless QT_QPA_PLATFORM says otherwise.
#include <QApplication>
#include <QElapsedTimer>
#include <QMetaObject>
#include <QTimer>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "probecal/ui/live_trace_plot.hpp"

namespace {

struct Block {
  std::vector<double> t;
  std::vector<std::vector<double>> channels;
};

double Arg(int argc, char** argv, const char* name, double fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return std::atof(argv[i + 1]);
  }
  return fallback;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(p * v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  const double seconds = Arg(argc, argv, "--seconds", 30.0);
  const double rate = Arg(argc, argv, "--rate", 1000.0);
  const int block = static_cast<int>(Arg(argc, argv, "--block", 50));
  const int width = static_cast<int>(Arg(argc, argv, "--width", 1280));
  const int height = static_cast<int>(Arg(argc, argv, "--height", 480));
  constexpr int kChannels = 6;

  probecal::ui::LiveTracePlot plot({"P1", "P2", "P3", "P4", "P5", "q"});
  plot.resize(width, height);
  plot.setWindowSeconds(30.0);
  plot.show();

  std::vector<double> append_ms;
  std::vector<double> frame_ms;  // UI time per redraw period: appends since the last + redraw
  double pending_append_ms = 0.0;
  std::uint64_t sent = 0;
  std::atomic<bool> done{false};
  QElapsedTimer loop_clock;
  loop_clock.start();
  double max_gap_ms = 0.0;
  qint64 last_tick = 0;
  QTimer gap_probe;  // how long the event loop can be blocked: its ticks should come every 5 ms
  QObject::connect(&gap_probe, &QTimer::timeout, [&] {
    const qint64 now = loop_clock.nsecsElapsed();
    if (last_tick > 0) max_gap_ms = std::max(max_gap_ms, (now - last_tick) / 1e6);
    last_tick = now;
  });
  gap_probe.start(5);
  plot.setRedrawInterval(0);  // the bench drives the 30 Hz redraw itself, to time it
  QTimer redraw;
  QObject::connect(&redraw, &QTimer::timeout, [&] {
    QElapsedTimer w;
    w.start();
    plot.refresh();
    frame_ms.push_back(pending_append_ms + w.nsecsElapsed() / 1e6);
    pending_append_ms = 0.0;
  });
  redraw.start(33);

  std::thread producer([&] {
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t total = static_cast<std::uint64_t>(seconds * rate);
    for (std::uint64_t i = 0; i < total; i += static_cast<std::uint64_t>(block)) {
      auto b = std::make_shared<Block>();
      const int n = static_cast<int>(std::min<std::uint64_t>(block, total - i));
      b->channels.assign(kChannels, std::vector<double>(static_cast<std::size_t>(n)));
      for (int k = 0; k < n; ++k) {
        const double t = static_cast<double>(i + static_cast<std::uint64_t>(k)) / rate;
        b->t.push_back(t);
        for (int c = 0; c < kChannels; ++c) {
          b->channels[c][k] = 600.0 * std::sin(2.0 * M_PI * (0.2 + 0.1 * c) * t) +
                              5.0 * std::sin(2.0 * M_PI * 47.0 * t + c);
        }
      }
      // In real time: block i is ready when its last sample has been measured.
      std::this_thread::sleep_until(start + std::chrono::duration<double>(b->t.back()));
      QMetaObject::invokeMethod(
          &plot,
          [&, b] {
            QElapsedTimer w;
            w.start();
            std::vector<std::span<const double>> channels(b->channels.begin(), b->channels.end());
            plot.append(b->t, channels);
            const double ms = w.nsecsElapsed() / 1e6;
            append_ms.push_back(ms);
            pending_append_ms += ms;
          },
          Qt::QueuedConnection);
      sent += static_cast<std::uint64_t>(n);
    }
    done = true;
  });
  QTimer finish;
  QObject::connect(&finish, &QTimer::timeout, [&] {
    if (done) {
      QTimer::singleShot(100, &app, &QApplication::quit);  // the last blocks drain first
      finish.stop();
    }
  });
  finish.start(50);
  QApplication::exec();
  producer.join();
  plot.refresh();

  const auto& s = plot.stats();
  const bool intact = s.received == sent && s.in_window + s.expired == s.received &&
                      static_cast<std::uint64_t>(plot.graph(0)->dataCount()) == s.in_window;
  double sum = 0.0;
  for (double f : frame_ms) sum += f;
  std::printf(
      "{\"channels\": %d, \"rate_hz\": %.0f, \"block\": %d, \"seconds\": %.1f, \"size\": "
      "\"%dx%d\",\n"
      " \"sent\": %llu, \"received\": %llu, \"in_window\": %llu, \"expired\": %llu, "
      "\"dropped\": %lld,\n"
      " \"frames\": %zu, \"frame_ms_mean\": %.3f, \"frame_ms_p99\": %.3f, \"frame_ms_max\": %.3f,\n"
      " \"append_ms_max\": %.3f, \"event_loop_max_gap_ms\": %.1f, \"ok\": %s}\n",
      kChannels, rate, block, seconds, width, height, static_cast<unsigned long long>(sent),
      static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.in_window),
      static_cast<unsigned long long>(s.expired),
      static_cast<long long>(sent) - static_cast<long long>(s.in_window + s.expired),
      frame_ms.size(), frame_ms.empty() ? 0.0 : sum / frame_ms.size(), Percentile(frame_ms, 0.99),
      frame_ms.empty() ? 0.0 : *std::max_element(frame_ms.begin(), frame_ms.end()),
      append_ms.empty() ? 0.0 : *std::max_element(append_ms.begin(), append_ms.end()), max_gap_ms,
      intact && !frame_ms.empty() && Percentile(frame_ms, 1.0) < 16.0 ? "true" : "false");
  return intact ? 0 : 1;
}
