// Running a pipeline config through the registry that ships, for stage
// tests that go through the engine.
#pragma once

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/runner.h"
#include "pipeline/session.h"
#include "stages/register_stages.h"

namespace orpose::testing_stages {

// Runs `config` twice: the first time every one of `shards` shards runs,
// the second time every one comes from the cache.
inline void ExpectRunThenCached(const std::string& config, size_t shards) {
  StageRegistry registry;
  RegisterStages(&registry);
  for (int pass = 0; pass < 2; ++pass) {
    std::unique_ptr<Session> session;
    Status st = Session::Open(config, {}, registry, &session);
    ASSERT_TRUE(st.ok()) << st.message();
    RunReport report;
    st = RunPipeline(*session, {}, &report);
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_TRUE(report.ok());
    EXPECT_EQ(report.results.size(), shards);
    EXPECT_EQ(report.Count(pass == 0 ? ShardOutcome::kRan : ShardOutcome::kCached), static_cast<int>(shards))
        << (pass == 0 ? "first run" : "second run");
  }
}

}  // namespace orpose::testing_stages
