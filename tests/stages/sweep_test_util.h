// Helpers for the sweep tests (tests/stages/sweep_*_test.cc).
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "stages/sweep/sweep_config.h"
#include "stages/sweep/sweep_plan.h"
#include "tests/pipeline/fixtures.h"

namespace orpose::sweep::testing {

inline std::string WriteText(const std::string& path, const std::string& text) {
  EXPECT_TRUE(WriteFileAtomic(path, text).ok()) << path;
  return path;
}

// Writes `yaml` to DIR/sweep.yaml and loads it.
inline Status LoadText(const std::string& dir, const std::string& yaml, SweepConfig* cfg,
                       const std::vector<std::string>& sets = {}) {
  return LoadSweepConfig(WriteText(dir + "/sweep.yaml", yaml), sets, cfg);
}

inline SweepPlan PlanOf(const std::string& dir, const std::string& yaml, SweepConfig* cfg,
                        const std::vector<std::string>& sets = {}) {
  SweepPlan plan;
  const Status st = LoadText(dir, yaml, cfg, sets);
  EXPECT_TRUE(st.ok()) << st.message();
  if (!st.ok()) return plan;
  const Status ps = MakePlan(*cfg, &plan);
  EXPECT_TRUE(ps.ok()) << ps.message();
  return plan;
}

}  // namespace orpose::sweep::testing
