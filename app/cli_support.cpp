#include "cli_support.hpp"

#include <QDateTime>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string_view>

#include "probecal/calibration/pcf_import.hpp"
#include "probecal/core/delimited_text.hpp"
#include "probecal/core/file_io.hpp"

namespace probecal::app {
namespace {
std::vector<std::string> raw_arguments;
}  // namespace

int RefuseOutput(std::string_view command, const std::string& output,
                 const std::vector<std::string>& inputs) {
  if (output.empty()) return 0;
  const std::vector<std::filesystem::path> paths(inputs.begin(), inputs.end());
  if (auto ok = CheckOutputPath(output, paths); !ok) return Fail(command, ok.error());
  return 0;
}

void QuietHeadlessQtNotices() {
  static QtMessageHandler previous = nullptr;
  previous = qInstallMessageHandler(
      [](QtMsgType type, const QMessageLogContext& context, const QString& message) {
        if (message.startsWith(QLatin1String("QStandardPaths: XDG_RUNTIME_DIR not set"))) return;
        if (previous != nullptr) previous(type, context, message);
      });
}

void KeepRawArguments(int argc, char** argv) { raw_arguments.assign(argv, argv + argc); }

std::string CommandLine(const QStringList& arguments) {
  // (Through QString: bytes that are not UTF-8 become U+FFFD, so JSON and NetCDF text stay valid.)
  std::vector<std::string> words;
  if (raw_arguments.size() > 1) {
    for (auto it = raw_arguments.begin() + 1; it != raw_arguments.end(); ++it) {
      words.push_back(QString::fromLocal8Bit(*it).toStdString());
    }
  } else {
    for (const QString& a : arguments) words.push_back(a.toStdString());
  }
  // Quoted as a POSIX shell reads them back: a word with anything but [A-Za-z0-9_./=:,+@%-]
  // goes in single quotes ('\'' for a quote inside).
  std::string line = "probecal";
  for (const std::string& w : words) {
    const bool plain = !w.empty() && std::ranges::all_of(w, [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
             std::string_view("_./=:,+@%-").find(c) != std::string_view::npos;
    });
    line += ' ';
    if (plain) {
      line += w;
      continue;
    }
    line += '\'';
    for (char c : w) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

std::string PathBytes(const QString& value) {
  std::string text = value.toStdString();
  if (!value.contains(QChar::ReplacementCharacter)) return text;
  // Bytes that are not UTF-8 came in as U+FFFD: find the argument (or --name=value) they were.
  for (const std::string& raw : raw_arguments) {
    if (QString::fromLocal8Bit(raw) == value) return raw;
    const auto eq = raw.find('=');
    if (raw.starts_with("-") && eq != std::string::npos &&
        QString::fromLocal8Bit(raw.substr(eq + 1)) == value) {
      return raw.substr(eq + 1);
    }
  }
  return text;
}

std::string PathValue(const QCommandLineParser& parser, const QString& name) {
  return PathBytes(parser.value(name));
}

int Fail(std::string_view command, const Error& error, int exit_code) {
  std::fprintf(stderr, "probecal %.*s: error: %s\n", static_cast<int>(command.size()),
               command.data(), error.ToString().c_str());
  if (exit_code >= 0) return exit_code;
  switch (error.code) {
    case ErrorCode::kParse:
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kUnsupported:
    case ErrorCode::kIo:
      return kExitBadInput;
    case ErrorCode::kNumerical:
    case ErrorCode::kCancelled:
      break;
  }
  return kExitFailure;
}

int FailUsage(std::string_view command, const QString& message) {
  std::fprintf(stderr, "probecal %.*s: error: %s (see probecal %.*s --help)\n",
               static_cast<int>(command.size()), command.data(), qPrintable(message),
               static_cast<int>(command.size()), command.data());
  return kExitBadInput;
}

bool ParseOrExplain(QCommandLineParser& parser, const QStringList& arguments, int& exit_code) {
  const QString command = arguments.value(0);
  parser.addHelpOption();
  QStringList argv = arguments;
  argv[0] = QStringLiteral("probecal ") + command;
  if (!parser.parse(argv)) {
    exit_code = FailUsage(command.toStdString(), parser.errorText());
    return false;
  }
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    exit_code = kExitOk;
    return false;
  }
  if (!parser.positionalArguments().isEmpty()) {
    exit_code =
        FailUsage(command.toStdString(),
                  QStringLiteral("unexpected argument '%1'").arg(parser.positionalArguments()[0]));
    return false;
  }
  return true;
}

ProgressCallback StderrProgress(bool force) {
  if (!force && ::isatty(STDERR_FILENO) == 0) return {};
  const auto start = std::chrono::steady_clock::now();
  return [start](double fraction, std::string_view stage) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string eta = "";
    if (fraction > 0.02 && fraction < 1.0) {
      eta = "  ETA " + Fixed(elapsed * (1.0 - fraction) / fraction, 0) + " s";
    }
    std::fprintf(stderr, "\r[%3.0f%%] %-40.40s%s\033[K", 100.0 * fraction,
                 std::string(stage).c_str(), eta.c_str());
    if (fraction >= 1.0) std::fputc('\n', stderr);
    std::fflush(stderr);
    return true;
  };
}

calibration::SourceFile DescribeSource(const std::string& path) {
  auto described = calibration::DescribeSourceFile(path);
  return described ? *described : calibration::SourceFile{path, {}, 0};
}

calibration::Provenance MakeProvenance(const std::vector<std::string>& sources,
                                       const QStringList& arguments) {
  calibration::Provenance p;
  for (const auto& s : sources) p.sources.push_back(DescribeSource(s));
  p.created_utc = QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString();
  p.software = std::string("probecal ") + PROBECAL_VERSION;
  p.command = CommandLine(arguments);
  return p;
}

std::string Fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

std::string Pad(std::string_view text, std::size_t width, bool right_align) {
  std::string s(text);
  if (s.size() >= width) return s;
  const std::string fill(width - s.size(), ' ');
  return right_align ? fill + s : s + fill;
}

Result<std::vector<double>> ParseNumberList(const QString& text, const char* what) {
  std::vector<double> out;
  for (const QString& item : text.split(QLatin1Char(','), Qt::SkipEmptyParts)) {
    const auto v = text::ParseDouble(item.toStdString());
    if (!v) {
      return MakeError(ErrorCode::kInvalidArgument,
                       std::string(what) + ": '" + item.toStdString() + "' is not a number");
    }
    out.push_back(*v);
  }
  if (out.empty())
    return MakeError(ErrorCode::kInvalidArgument, std::string(what) + ": empty list");
  return out;
}

}  // namespace probecal::app
