#include "bad_input_case.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace probecal::bad_input {
namespace {

[[noreturn]] void Die(const std::string& where, const std::string& message) {
  std::fprintf(stderr, "bad-input table %s: %s\n", where.c_str(), message.c_str());
  std::exit(2);
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

void Append(std::string& to, const std::string& line) {
  if (!to.empty()) to += '\n';
  to += line;
}

void ReadFile(const std::filesystem::path& file, std::vector<Case>& cases) {
  std::ifstream in(file);
  if (!in) Die(file.string(), "cannot open");
  std::string line, last_key;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = file.filename().string() + ":" + std::to_string(number);
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      if (line.back() != ']') Die(where, "a case header is [name]");
      Case c;
      c.name = line.substr(1, line.size() - 2);
      c.origin = where;
      cases.push_back(std::move(c));
      last_key.clear();
      continue;
    }
    if (cases.empty()) Die(where, "a key before the first [case]");
    Case& c = cases.back();
    if (line[0] == ' ' || line[0] == '\t') {  // continues the previous setup/run/what
      if (last_key == "setup")
        Append(c.setup, Trim(line));
      else if (last_key == "run")
        Append(c.run, Trim(line));
      else if (last_key == "what")
        c.what += " " + Trim(line);
      else
        Die(where, "only what/setup/run continue on indented lines");
      continue;
    }
    const auto colon = line.find(':');
    if (colon == std::string::npos) Die(where, "expected key: value");
    const std::string key = line.substr(0, colon);
    const std::string value = Trim(line.substr(colon + 1));
    last_key = key;
    if (key == "what")
      c.what = value;
    else if (key == "setup")
      Append(c.setup, value);
    else if (key == "run")
      Append(c.run, value);
    else if (key == "stderr")
      c.stderr.push_back(value);
    else if (key == "stdout")
      c.stdout.push_back(value);
    else if (key == "may-change")
      c.may_change.push_back(value);
    else if (key == "memory-limit")
      c.memory_limit = value != "off";
    else if (key == "exit" || key == "timeout") {
      double v = 0;
      const auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (ec != std::errc() || p != value.data() + value.size()) Die(where, "not a number");
      if (key == "exit")
        c.exit_code = static_cast<int>(v);
      else
        c.timeout_s = v;
    } else {
      Die(where, "unknown key '" + key + "'");
    }
  }
}

std::string Cell(std::string text) {
  std::string out;
  for (char ch : text) {
    if (ch == '|')
      out += "\\|";
    else if (ch == '\n')
      out += ' ';
    else
      out += ch;
  }
  return out;
}

}  // namespace

std::vector<Case> LoadCases(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".cases") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Case> cases;
  for (const auto& f : files) ReadFile(f, cases);
  std::set<std::string> names;
  for (const Case& c : cases) {
    if (c.run.empty()) Die(c.origin, c.name + ": no run");
    if (c.what.empty()) Die(c.origin, c.name + ": no what");
    if (!names.insert(c.name).second) Die(c.origin, "a second case " + c.name);
    if (c.exit_code != 0 && c.stderr.empty()) {
      Die(c.origin, c.name + ": a failing case must say what its message names (stderr:)");
    }
  }
  return cases;
}

std::string MarkdownTable(const std::vector<Case>& cases) {
  std::ostringstream out;
  out << "| case | input | exit | the output names |\n|---|---|---|---|\n";
  for (const Case& c : cases) {
    std::string words;
    for (const auto& w : c.stderr) words += (words.empty() ? "`" : ", `") + w + "`";
    for (const auto& w : c.stdout) words += (words.empty() ? "stdout `" : ", stdout `") + w + "`";
    out << "| " << Cell(c.name) << " | " << Cell(c.what) << " | " << c.exit_code << " | "
        << Cell(words) << " |\n";
  }
  return out.str();
}

}  // namespace probecal::bad_input
