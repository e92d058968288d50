// The bad-input suite's case table (issue 17): every case is a careless or hostile use of a
// `probecal` command, read from tests/bad_input/cases/*.cases, and what must happen instead:
// the exit code, the words the error must name (file, line, field, argument), and that nothing
// in the case's folder was created, changed or removed. The format is in docs/bad-input.md.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace probecal::bad_input {

struct Case {
  std::string name;                     // "group.short-name", unique
  std::string what;                     // one line for the docs table
  std::string setup;                    // shell run before the snapshot (exit 77: skip the case)
  std::string run;                      // shell; `probecal` is the executable under test
  int exit_code = 2;                    // expected exit status of `run`
  std::vector<std::string> stderr;      // each must occur in stderr
  std::vector<std::string> stdout;      // each must occur in stdout
  std::vector<std::string> may_change;  // paths (relative) the command may create or change
  double timeout_s = 20.0;              // a hang guard, not a speed assertion
  bool memory_limit = true;             // run under `ulimit -v` (not in sanitizer builds)
  std::string origin;                   // "file.cases:line"
};

inline void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// Reads every *.cases file below `dir`, sorted by name. Syntax errors abort with the file and
// line (a broken table must not pass by running fewer cases).
std::vector<Case> LoadCases(const std::filesystem::path& dir);

// The docs table: one row per case (name, what, expected exit, the words of the message).
std::string MarkdownTable(const std::vector<Case>& cases);

}  // namespace probecal::bad_input
