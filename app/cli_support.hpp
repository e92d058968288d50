// Shared plumbing of the subcommands: exit codes, error printing, the stderr progress line,
// file hashing for provenance, and small text-table formatting.
#pragma once

#include <QCommandLineParser>
#include <QString>
#include <QStringList>

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/progress.hpp"

namespace probecal::app {

// Exit codes shared by every subcommand.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,     // the work itself failed (numerical, I/O while writing)
  kExitBadInput = 2,    // bad command line or bad input file
  kExitGateFailed = 3,  // the result was computed but missed its acceptance limits
};

// Prints "probecal <command>: error: <error>" to stderr and returns `exit_code`, or when it is
// negative the code that fits the error (input problems, unreadable files included, give
// kExitBadInput; numerical failures kExitFailure). Failed writes pass kExitFailure.
int Fail(std::string_view command, const Error& error, int exit_code = -1);
int FailUsage(std::string_view command, const QString& message);

// Parses `arguments` (arguments[0] is the subcommand name); on --help prints help and returns
// false with exit_code 0, on errors prints them and returns false with kExitBadInput.
bool ParseOrExplain(QCommandLineParser& parser, const QStringList& arguments, int& exit_code);

// Refuses an output before any work starts (CheckOutputPath: not over a device, FIFO or
// folder, not over one of `inputs`, into an existing folder); prints the error and returns
// kExitBadInput, or 0 when `output` is empty or fine.
int RefuseOutput(std::string_view command, const std::string& output,
                 const std::vector<std::string>& inputs);

// The process's own argument bytes (main keeps them): a path given with bytes that are not
// UTF-8 ('out\xff.csv') is used as given, not as the U+FFFD of its QString.
void KeepRawArguments(int argc, char** argv);
// The command line as the user ran it ("probecal flight correct --config 'my flight.json'"),
// shell-quoted, for provenance (`history`, `command`); `arguments` when main kept none.
std::string CommandLine(const QStringList& arguments);
// The value of option `name` as a path: the raw bytes of the argument it came from.
std::string PathValue(const QCommandLineParser& parser, const QString& name);
std::string PathBytes(const QString& value);

// Drops Qt's "QStandardPaths: XDG_RUNTIME_DIR not set" notice (headless on CI there is none,
// and nothing of probecal needs one); every other Qt message passes unchanged. Call before the
// QApplication exists.
void QuietHeadlessQtNotices();

// A progress line on stderr ("\r[ 42%] stage  ETA 3 s") when stderr is a terminal or forced.
ProgressCallback StderrProgress(bool force);

calibration::SourceFile DescribeSource(const std::string& path);
calibration::Provenance MakeProvenance(const std::vector<std::string>& sources,
                                       const QStringList& arguments);

std::string Fixed(double value, int digits);
std::string Pad(std::string_view text, std::size_t width, bool right_align = true);

// Parses "0.10,0.20" into numbers.
Result<std::vector<double>> ParseNumberList(const QString& text, const char* what);

}  // namespace probecal::app
