#include "probecal/ui/termination_signals.hpp"

#include <QSocketNotifier>

#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <csignal>

namespace probecal::ui {
namespace {

constexpr std::array<int, 3> kSignals = {SIGTERM, SIGINT, SIGHUP};
int pipe_fds[2] = {-1, -1};  // [0] written by the handler, [1] read by the notifier
std::array<struct sigaction, kSignals.size()> previous{};

extern "C" void WriteSignal(int sig) {
  const unsigned char byte = static_cast<unsigned char>(sig);
  [[maybe_unused]] const ssize_t n = ::write(pipe_fds[0], &byte, 1);
}

}  // namespace

TerminationSignals::TerminationSignals(QWidget* window, QObject* parent)
    : QObject(parent), window_(window) {
  if (pipe_fds[0] >= 0) return;  // another instance holds the signals
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pipe_fds) != 0) {
    pipe_fds[0] = pipe_fds[1] = -1;
    return;
  }
  notifier_ = new QSocketNotifier(pipe_fds[1], QSocketNotifier::Read, this);
  connect(notifier_, &QSocketNotifier::activated, this, &TerminationSignals::Handle);
  for (std::size_t i = 0; i < kSignals.size(); ++i) {
    struct sigaction sa {};
    sa.sa_handler = WriteSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(kSignals[i], &sa, &previous[i]);
  }
}

TerminationSignals::~TerminationSignals() {
  if (notifier_ == nullptr) return;
  for (std::size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &previous[i], nullptr);
  delete notifier_;
  notifier_ = nullptr;
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
  pipe_fds[0] = pipe_fds[1] = -1;
}

void TerminationSignals::Handle() {
  unsigned char byte = 0;
  if (::read(pipe_fds[1], &byte, 1) != 1) return;
  Q_EMIT received(byte);
  if (window_) window_->close();  // closeEvent: stop the rig, close devices, save settings
}

}  // namespace probecal::ui
