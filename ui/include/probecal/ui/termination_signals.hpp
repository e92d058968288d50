// SIGTERM, SIGINT and SIGHUP close the workstation as its close button does (issue 17): the
// window's closeEvent stops the rig's motion, closes the devices and saves the settings, and the
// application exits 0 instead of dying of the signal's default action (exit 143). The handler
// only writes the signal number into a socket pair (async-signal-safe); a QSocketNotifier on the
// other end does the closing in the event loop (Qt's "Calling Qt Functions From Unix Signal
// Handlers").
#pragma once

#include <QObject>
#include <QPointer>
#include <QWidget>

class QSocketNotifier;

namespace probecal::ui {

class TerminationSignals : public QObject {
  Q_OBJECT
 public:
  // One per process at a time; restores the previous handlers when destroyed.
  explicit TerminationSignals(QWidget* window, QObject* parent = nullptr);
  ~TerminationSignals() override;
  TerminationSignals(const TerminationSignals&) = delete;
  TerminationSignals& operator=(const TerminationSignals&) = delete;

  [[nodiscard]] bool installed() const { return notifier_ != nullptr; }

 Q_SIGNALS:
  void received(int signal_number);

 private:
  void Handle();
  QPointer<QWidget> window_;
  QSocketNotifier* notifier_ = nullptr;
};

}  // namespace probecal::ui
