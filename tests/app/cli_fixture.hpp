// The fixture of the command-line tests: runs the real `probecal` executable through the shell
// in a fresh temporary folder and captures exit code, stdout and stderr.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "probecal/core/file_io.hpp"

namespace probecal::cli_test {

namespace fs = std::filesystem;

struct CommandResult {
  int code = -1;
  std::string out, err;
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("probecal-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `env`: variables for the command ("NAME=value ...", empty: none).
  CommandResult Probecal(const std::string& args, const std::string& env = {}) const {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = (env.empty() ? std::string() : "env " + env + " ") + "'" +
                            PROBECAL_EXE + "' " + args + " >'" + out.string() + "' 2>'" +
                            err.string() + "'";
    const int status = std::system(cmd.c_str());
    CommandResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = probecal::ReadFileBytes(out).value_or("");
    r.err = probecal::ReadFileBytes(err).value_or("");
    return r;
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }

  fs::path dir_;
};

}  // namespace probecal::cli_test
