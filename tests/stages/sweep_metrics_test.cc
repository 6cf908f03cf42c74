// Metrics from unit outputs: JSON pointers and dotted paths with key=value
// picks (an `orpose eval --out` table), JSON Lines with where / reduce / per
// (a run record's shards.jsonl), and errors that name what is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "stages/sweep/sweep_metrics.h"
#include "tests/stages/sweep_test_util.h"

namespace orpose::sweep {
namespace {

using testing::WriteText;

// The shape of `orpose eval pck --out BASE` BASE.json.
const char* kEval = R"J({"command": "eval pck", "tables": [
  {"id": "pck", "rows": [{"": "PCK", "Head": 90.0, "Mean": 87.5}]},
  {"id": "pck_joints", "rows": [{"Joint": "head", "PCK (%)": 91.0}, {"Joint": "neck", "PCK (%)": null}]},
  {"id": "ms", "rows": [{"x/y": {"mean": 2.5, "std": 0.5, "n": 3}}]}]})J";

const char* kShards = R"({"stage": "depth_decode", "summary": {"items_ok": 4, "wall_s": 0.5}}
{"stage": "features", "summary": {"items_ok": 4, "wall_s": 1.0, "counts": {"bytes": 4000}}}

{"stage": "features", "summary": {"items_ok": 2, "wall_s": 2.0, "counts": {"bytes": 3000}}}
)";

MetricSpec Spec(const std::string& path, const std::string& reduce = "") {
  MetricSpec m;
  m.name = "m";
  m.path = path;
  m.reduce = reduce;
  return m;
}

class SweepMetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_stages::FreshDir("sweep_metrics");
    eval_ = WriteText(dir_ + "/pck.json", kEval);
    shards_ = WriteText(dir_ + "/shards.jsonl", kShards);
  }
  double Read(const MetricSpec& m, const std::string& file) {
    double v = -1;
    const Status st = ReadMetric(m, file, &v);
    EXPECT_TRUE(st.ok()) << st.message();
    return v;
  }
  std::string Error(const MetricSpec& m, const std::string& file) {
    double v = -1;
    const Status st = ReadMetric(m, file, &v);
    EXPECT_FALSE(st.ok());
    return st.message();
  }
  std::string dir_, eval_, shards_;
};

TEST_F(SweepMetricsTest, PathsIntoAJsonDocument) {
  EXPECT_EQ(Read(Spec("tables.0.rows.0.Mean"), eval_), 87.5);
  EXPECT_EQ(Read(Spec("/tables/0/rows/0/Mean"), eval_), 87.5);
  EXPECT_EQ(Read(Spec("tables.id=pck.rows.0.Head"), eval_), 90.0);
  EXPECT_EQ(Read(Spec("/tables/id=pck_joints/rows/Joint=head/PCK (%)"), eval_), 91.0);
  EXPECT_EQ(Read(Spec("/tables/id=ms/rows/0/x~1y"), eval_), 2.5);  // a mean ± std cell: its mean
  EXPECT_TRUE(std::isnan(Read(Spec("tables.id=pck_joints.rows.Joint=neck.PCK (%)"), eval_)));
}

TEST_F(SweepMetricsTest, ErrorsSayWhatIsMissing) {
  std::string e = Error(Spec("tables.id=pck.rows.0.Meen"), eval_);
  EXPECT_NE(e.find("no key 'Meen' at 'tables.id=pck.rows.0' (keys: '', 'Head', 'Mean')"), std::string::npos) << e;
  e = Error(Spec("tables.id=pk.rows"), eval_);
  EXPECT_NE(e.find("no item with id = 'pk' in the list at 'tables'"), std::string::npos) << e;
  e = Error(Spec("tables.7"), eval_);
  EXPECT_NE(e.find("index 7 at 'tables': the list has 3 items"), std::string::npos) << e;
  e = Error(Spec("command"), eval_);
  EXPECT_NE(e.find("expected a number, got string"), std::string::npos) << e;
  e = Error(Spec("a"), dir_ + "/absent.json");
  EXPECT_NE(e.find("metric 'm'"), std::string::npos) << e;
  EXPECT_NE(e.find("absent.json': cannot read the file"), std::string::npos) << e;
  e = Error(Spec("summary.wall_s"), shards_);
  EXPECT_NE(e.find("3 records match; without 'reduce' exactly one must"), std::string::npos) << e;
}

TEST_F(SweepMetricsTest, JsonLinesWithWhereReduceAndPer) {
  MetricSpec m = Spec("summary.wall_s", "sum");
  m.where = {{"stage", "features"}};
  EXPECT_DOUBLE_EQ(Read(m, shards_), 3.0);
  m.reduce = "mean";
  EXPECT_DOUBLE_EQ(Read(m, shards_), 1.5);
  m.reduce = "max";
  EXPECT_DOUBLE_EQ(Read(m, shards_), 2.0);
  m.reduce = "count";
  EXPECT_DOUBLE_EQ(Read(m, shards_), 2.0);
  m.reduce = "sum";
  m.path = "summary.counts.bytes";
  m.per = "summary.items_ok";
  EXPECT_DOUBLE_EQ(Read(m, shards_), 7000.0 / 6.0);
  m.where = {{"stage", "depth_decode"}};
  m.reduce = "";
  m.per.clear();
  m.path = "summary.items_ok";
  EXPECT_DOUBLE_EQ(Read(m, shards_), 4.0);
  m.where = {{"stage", "nothing"}};
  m.reduce = "sum";
  EXPECT_NE(Error(m, shards_).find("no record matches 'where'"), std::string::npos);
}

}  // namespace
}  // namespace orpose::sweep
