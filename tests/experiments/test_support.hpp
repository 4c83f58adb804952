#pragma once
// What the tests of runs share (tests/experiments, tests/studies, tests/launch): a folder of their
// own per test, a file's bytes, a quiet run request.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "experiments/experiments.hpp"

namespace tdswitch::experiments::testing {

// /tmp/tdswitch-<what>-<pid>-<test name>, empty at the start, removed at the end.
struct TempDir {
  explicit TempDir(const std::string& what)
      : path(std::filesystem::temp_directory_path() /
             ("tdswitch-" + what + "-" + std::to_string(::getpid()) + "-" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::filesystem::path path;
};

inline std::string bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// `experiment` with its game's defaults, writing to `out`, without progress lines.
inline RunRequest quiet_request(const std::string& experiment, const std::filesystem::path& out) {
  RunRequest r;
  r.experiment = experiment;
  r.out = out;
  r.config = assembly::Config(assembly::game_of_experiment(experiment));
  r.quiet = true;
  return r;
}

}  // namespace tdswitch::experiments::testing
