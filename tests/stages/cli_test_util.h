// Running `orpose ...` in-process from a test: the command line through
// RunCli with a given registry and command table, stdout and stderr captured.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "pipeline/cli.h"
#include "pipeline/registry.h"

namespace orpose::testing_stages {

struct CliResult {
  int code = -1;
  std::string out, err;
};

// `args` without the program name ("eval", "pck", ...).
inline CliResult RunCliCaptured(const StageRegistry& registry, const CommandTable& table,
                                std::vector<std::string> args) {
  args.insert(args.begin(), "orpose");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  CliResult r;
  r.code = RunCli(static_cast<int>(argv.size()), argv.data(), registry, table);
  std::fflush(stdout);
  std::fflush(stderr);
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

// The JSON of `path` (null, with a test failure, when it cannot be read).
inline nlohmann::json ReadJsonFile(const std::string& path) {
  std::string text;
  EXPECT_TRUE(ReadFileToString(path, &text).ok()) << path;
  return text.empty() ? nlohmann::json() : nlohmann::json::parse(text);
}

}  // namespace orpose::testing_stages
