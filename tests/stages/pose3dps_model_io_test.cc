// The 3DPS model file: round trip, hash stability, and refusals that name
// the file and the field (model_io.h).
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/synthetic_model.h"
#include "tests/pipeline/fixtures.h"

namespace orpose {
namespace {
using nlohmann::json;

Pose3dpsModel Small(PairwiseType t = PairwiseType::kPsi3D4) {
  SyntheticModelSpec spec;
  spec.parts = 10;
  spec.mixtures = 2;
  spec.feature_dims = 3;
  spec.filter_rows = 2;
  spec.filter_cols = 3;
  spec.pairwise = t;
  return MakeSyntheticModel(spec);
}

TEST(Pose3dpsModelIo, RoundTripsEveryTypeExactly) {
  const std::string dir = testing_stages::FreshDir("pose3dps_model_io");
  for (PairwiseType t : {PairwiseType::kPsi2D, PairwiseType::kPsi3D1, PairwiseType::kPsi3D2, PairwiseType::kPsi3D3,
                         PairwiseType::kPsi3D4}) {
    const Pose3dpsModel m = Small(t);
    const std::string path = dir + "/model_" + PairwiseTypeName(t) + ".json";
    ASSERT_TRUE(WriteModelJson(path, m).ok());
    Pose3dpsModel back;
    Status st = ReadModelJson(path, &back);
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_EQ(ModelHash(back), ModelHash(m));
    EXPECT_EQ(ModelToJsonText(back), ModelToJsonText(m));
    EXPECT_EQ(back.parts[3].mixtures[1].filter, m.parts[3].mixtures[1].filter);
    EXPECT_EQ(back.parts[3].mixtures[1].deformation, m.parts[3].mixtures[1].deformation);
    EXPECT_EQ(back.pairwise, t);
  }
}

TEST(Pose3dpsModelIo, HashIgnoresFormattingButNotContent) {
  const Pose3dpsModel m = Small();
  json j = json::parse(ModelToJsonText(m));
  Pose3dpsModel a, b;
  ASSERT_TRUE(ParseModelJson(j.dump(), "compact", &a).ok());
  ASSERT_TRUE(ParseModelJson(j.dump(4), "indented", &b).ok());
  EXPECT_EQ(ModelHash(a), ModelHash(b));
  j["parts"][2]["mixtures"][0]["bias"] = 0.123;
  ASSERT_TRUE(ParseModelJson(j.dump(), "edited", &b).ok());
  EXPECT_NE(ModelHash(a), ModelHash(b));
}

// Applies `edit` to a valid model's JSON and expects a refusal containing `want`.
void ExpectRefused(const std::function<void(json&)>& edit, const std::string& want) {
  json j = json::parse(ModelToJsonText(Small()));
  edit(j);
  Pose3dpsModel m;
  Status st = ParseModelJson(j.dump(), "bad.json", &m);
  ASSERT_FALSE(st.ok()) << want;
  EXPECT_NE(st.message().find("model 'bad.json'"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find(want), std::string::npos) << st.message();
}

TEST(Pose3dpsModelIo, RefusesBadFilesNamingTheField) {
  ExpectRefused([](json& j) { j["version"] = 3; }, "version: this build reads versions 1 to 2, the file is version 3");
  ExpectRefused([](json& j) { j["version"] = 0; }, "version: this build reads versions 1 to 2");
  // Version-2 keys in a version-1 file.
  ExpectRefused([](json& j) { j["parts"][2]["max_length_m"] = 0.4; },
                "parts[2].max_length_m: needs format version 2, the file is version 1");
  ExpectRefused([](json& j) { j["model_height_px"] = 200; }, "model_height_px: needs format version 2");
  ExpectRefused([](json& j) { j["format"] = "other"; }, "format: expected 'orpose.pose3dps_model'");
  ExpectRefused([](json& j) { j["pairwise"] = "psi3d_9"; }, "pairwise: 'psi3d_9'");
  ExpectRefused([](json& j) { j["colour"] = 1; }, "colour: unknown key");
  ExpectRefused([](json& j) { j.erase("cell_size"); }, "cell_size: missing");
  ExpectRefused([](json& j) { j["parts"][1]["joint"] = "knee"; }, "parts[1].joint: 'knee' is not an MVOR joint");
  ExpectRefused([](json& j) { j["parts"][1]["parent"] = "wrist"; }, "parts[1].parent: no part 'wrist'");
  ExpectRefused([](json& j) { j["parts"][2]["mixtures"][1]["filter"].erase(0); }, "parts[2].mixtures[1].filter: has 17");
  ExpectRefused([](json& j) { j["parts"][2]["mixtures"][0]["deformation"].push_back(1); },
                "parts[2].mixtures[0].deformation: psi3d_4 needs 5 weights, got 6");
  ExpectRefused([](json& j) { j["parts"][2]["mixtures"][0]["mean"].erase("length_m"); },
                "parts[2].mixtures[0].mean.length_m: missing");
  ExpectRefused([](json& j) { j["parts"][3]["cooccurrence"][0].push_back(0); }, "parts[3].cooccurrence: rows need");
  ExpectRefused([](json& j) { j["parts"][0]["parent"] = "neck"; }, "parts[0].mixtures[0].deformation: missing");
  ExpectRefused(
      [](json& j) {
        j["parts"][2]["parent"] = "left_elbow";  // neck -> left_shoulder -> left_elbow -> left_shoulder
      },
      "do not form one tree");
  ExpectRefused([](json& j) { j["parts"][2]["mixtures"][0]["bias"] = "high"; }, "parts[2].mixtures[0].bias: must be a number");
}

TEST(Pose3dpsModelIo, VersionOneModelsAreWrittenAsBefore) {
  // A model without the version-2 fields is written as version 1 with no
  // new key: the same file and hash as before version 2 existed.
  const Pose3dpsModel m = Small();
  const json j = json::parse(ModelToJsonText(m));
  EXPECT_EQ(j["version"], 1);
  EXPECT_FALSE(j.contains("model_height_px"));
  for (const json& p : j["parts"]) EXPECT_FALSE(p.contains("max_length_m"));
}

TEST(Pose3dpsModelIo, EdgeLengthsAndModelHeightRoundTripAsVersionTwo) {
  const std::string dir = testing_stages::FreshDir("pose3dps_model_io_v2");
  Pose3dpsModel m = Small();
  m.parts[1].max_length_m = 0.35;
  m.parts[6].max_length_m = 0.9;  // = max_dist_3d_m: allowed
  m.model_height_px = 200;
  ASSERT_TRUE(m.Validate().ok()) << m.Validate().message();
  EXPECT_DOUBLE_EQ(m.EdgeMaxLength(1), 0.35);
  EXPECT_DOUBLE_EQ(m.EdgeMaxLength(2), m.max_dist_3d_m);  // 0: the model's
  ASSERT_TRUE(WriteModelJson(dir + "/m.json", m).ok());
  const json j = json::parse(ModelToJsonText(m));
  EXPECT_EQ(j["version"], 2);
  EXPECT_EQ(j["parts"][1]["max_length_m"], 0.35);
  EXPECT_FALSE(j["parts"][2].contains("max_length_m"));
  Pose3dpsModel back;
  Status st = ReadModelJson(dir + "/m.json", &back);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(back.parts[1].max_length_m, 0.35);
  EXPECT_EQ(back.parts[2].max_length_m, 0);
  EXPECT_EQ(back.model_height_px, 200);
  EXPECT_EQ(ModelHash(back), ModelHash(m));
  EXPECT_NE(ModelHash(back), ModelHash(Small()));
  // A version-1 file read by this build: the fields keep their defaults.
  Pose3dpsModel v1;
  ASSERT_TRUE(ParseModelJson(ModelToJsonText(Small()), "v1.json", &v1).ok());
  EXPECT_EQ(v1.model_height_px, 0);
  for (const PartModel& p : v1.parts) EXPECT_EQ(p.max_length_m, 0);
}

TEST(Pose3dpsModelIo, ValidateRefusesBadEdgeLengthsAndHeights) {
  auto refused = [](const std::function<void(Pose3dpsModel&)>& edit, const std::string& want,
                    PairwiseType t = PairwiseType::kPsi3D4) {
    Pose3dpsModel m = Small(t);
    edit(m);
    const Status st = m.Validate();
    ASSERT_FALSE(st.ok()) << want;
    EXPECT_NE(st.message().find(want), std::string::npos) << st.message();
  };
  refused([](Pose3dpsModel& m) { m.parts[2].max_length_m = 1.2; }, "parts[2].max_length_m: must be in (0, max_dist_3d_m = 0.9]");
  refused([](Pose3dpsModel& m) { m.parts[2].max_length_m = -0.1; }, "parts[2].max_length_m: must be in");
  refused([](Pose3dpsModel& m) { m.parts[2].max_length_m = std::nan(""); }, "parts[2].max_length_m: must be in");
  refused([](Pose3dpsModel& m) { m.parts[0].max_length_m = 0.3; }, "parts[0].max_length_m: the root part has no edge");
  refused([](Pose3dpsModel& m) { m.parts[3].max_length_m = 0.3; }, "parts[3].max_length_m: psi2d has no 3D part length",
          PairwiseType::kPsi2D);
  refused([](Pose3dpsModel& m) { m.model_height_px = -1; }, "model_height_px: must be a non-negative number");
  // Refused when read, naming the file and the field.
  json j = json::parse(ModelToJsonText(Small()));
  j["version"] = 2;
  j["parts"][4]["max_length_m"] = 2.0;
  Pose3dpsModel m;
  const Status st = ParseModelJson(j.dump(), "long.json", &m);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("model 'long.json': parts[4].max_length_m"), std::string::npos) << st.message();
}

TEST(Pose3dpsModelIo, Psi2dNeedsConcaveDeformation) {
  json j = json::parse(ModelToJsonText(Small(PairwiseType::kPsi2D)));
  j["parts"][4]["mixtures"][1]["deformation"][3] = 0.5;
  Pose3dpsModel m;
  Status st = ParseModelJson(j.dump(), "m.json", &m);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("parts[4].mixtures[1].deformation: psi2d needs negative quadratic"), std::string::npos)
      << st.message();
}

TEST(Pose3dpsModelIo, RefusesFeaturesThatDoNotMatch) {
  Pose3dpsModel m = Small();
  m.descriptors = {"ihog", "hdd"};
  EXPECT_TRUE(CheckFeatureContract(m, "m.json", {"ihog", "hdd"}, 3, 6).ok());
  Status st = CheckFeatureContract(m, "m.json", {"hdd", "ihog"}, 3, 6);
  EXPECT_EQ(st.message(), "model 'm.json': descriptors: the model expects ihog+hdd but the features are hdd+ihog");
  st = CheckFeatureContract(m, "m.json", {"ihog", "hdd"}, 32, 6);
  EXPECT_EQ(st.message(), "model 'm.json': feature_dims: the model expects 3 values per cell but the features have 32");
  st = CheckFeatureContract(m, "m.json", {"ihog", "hdd"}, 3, 8);
  EXPECT_EQ(st.message(), "model 'm.json': cell_size: the model expects 6-pixel cells but the features use 8");
}

TEST(Pose3dpsModelIo, MissingFileIsAnError) {
  Pose3dpsModel m;
  Status st = ReadModelJson("/nonexistent/model.json", &m);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("/nonexistent/model.json"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace orpose
