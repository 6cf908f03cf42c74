#include "stages/train/eval_only.h"

#include <cstdio>
#include <filesystem>

#include "io/atomic_file.h"
#include "stages/features/feature_set.h"
#include "stages/pose3dps/model_io.h"
#include "stages/train/heldout.h"

namespace orpose::train {
namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;

std::string Stem(const std::string& path) {
  return path.size() > 5 && path.substr(path.size() - 5) == ".json" ? path.substr(0, path.size() - 5) : path;
}

bool SamePath(const std::string& a, const std::string& b) {
  std::error_code ec;
  const fs::path ca = fs::weakly_canonical(a, ec), cb = fs::weakly_canonical(b, ec);
  return ec ? fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal() : ca == cb;
}

json FeaturesJson(const features::FeatureOptions& f) {
  return {{"descriptors", f.descriptors},
          {"cell_size", f.cell_size},
          {"levels_per_octave", f.levels_per_octave},
          {"filter_cells", f.filter_cells},
          {"pyramid", f.pyramid},
          {"person_height_m", f.person_height_m},
          {"model_height_px", f.model_height_px},
          {"margin_levels", f.margin_levels},
          {"holes_all_levels", f.holes_all_levels}};
}

}  // namespace

Status EvaluateOnly(TrainPartsOptions o, const EvalOnlyOptions& e, json* out, std::string* written) {
  if (o.evaluation.recordings.empty())
    return Status::Error("evaluation.recordings: no held-out recordings to evaluate the model on");
  if (!fs::exists(o.output))
    return Status::Error("model '" + o.output +
                         "' does not exist (the config's output): --eval-only evaluates a trained model; train it "
                         "first (orpose train parts CONFIG) or point output at one");
  Pose3dpsModel model;
  ORPOSE_RETURN_IF_ERROR(ReadModelJson(o.output, &model));
  std::string why;
  if (!o.features.Check(&why)) return Status::Error("features: " + why);
  const features::FeatureLayout layout = features::MakeLayout(o.features);
  std::vector<std::string> descriptors;
  for (const features::DescriptorBlock& b : layout.blocks) {
    if (b.name != "trunc") descriptors.push_back(b.name);
  }
  ORPOSE_RETURN_IF_ERROR(CheckFeatureContract(model, o.output, descriptors, layout.dims, o.features.cell_size));

  std::string height_source = "features.model_height_px (given)";
  if (!e.model_height_given) {
    if (model.model_height_px > 0) {
      o.features.model_height_px = model.model_height_px;
      height_source = "model file (model_height_px)";
    } else {
      o.features.model_height_px = o.model.model_height_px;
      height_source = "training config (model.model_height_px; the model file does not record it)";
    }
  }

  const std::string stem = Stem(o.output);
  const std::string path = e.out_path.empty() ? stem + ".eval-only.json" : e.out_path;
  const std::string results = Stem(path) + ".results.json";
  for (const std::string& p : {path, results}) {
    for (const std::string& kept : {o.output, stem + ".eval.json", stem + ".results.json", stem + ".train.json"}) {
      if (SamePath(p, kept))
        return Status::Error("--eval-out: '" + p + "' would overwrite '" + kept +
                             "', which training wrote; choose another path");
    }
  }
  std::fprintf(stderr, "train: evaluating %s on %zu held-out recording(s), %s pyramid (model_height_px %g from %s)\n",
               o.output.c_str(), o.evaluation.recordings.size(), o.features.pyramid.c_str(),
               o.features.model_height_px, height_source.c_str());
  json j;
  ORPOSE_RETURN_IF_ERROR(EvaluateHeldOut(model, o, results, &j));
  j["model"] = o.output;
  j["model_hash"] = ModelHash(model);
  j["features"] = FeaturesJson(o.features);
  j["features"]["model_height_px_source"] = height_source;
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(path, j.dump(2) + "\n"));
  *out = std::move(j);
  if (written) *written = path;
  return Status::Ok();
}

std::string HeldOutTable(const json& j) {
  std::string s;
  char line[256];
  auto add = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, args...);
    s += line;
  };
  add("%-22s %8s %8s\n", "PCK (%)", "thesis", "MVOR");
  for (const char* g : {"mean", "Head", "Shoulder", "Hip", "Elbow", "Wrist"})
    add("%-22s %8.1f %8.1f\n", g, j["pck_thesis"][g].get<double>(), j["pck_mvor"][g].get<double>());
  add("%-22s %8.3f\n", "AP normal", j["ap_voc_normal"].get<double>());
  add("%-22s %8.3f\n", "AP normal + difficult", j["ap_voc_difficult"].get<double>());
  add("%-22s %8d frames, %d persons, %d detections\n", "held out", j["frames"].get<int>(), j["persons"].get<int>(),
      j["detections"].get<int>());
  if (j.contains("timing_s_per_frame")) {
    const json& t = j["timing_s_per_frame"];
    add("%-22s %8.3f (features %.3f, scoring %.3f, 3DPS %.3f; loading %.3f more)\n", "s/frame, detection",
        t["detect"].get<double>(), t["features"].get<double>(), t["scoring"].get<double>(),
        t["pose3dps"].get<double>(), t["load"].get<double>());
  }
  if (j.contains("cpu_s_per_frame")) {
    const json& t = j["cpu_s_per_frame"];
    add("%-22s %8.3f (features %.3f, scoring %.3f, 3DPS %.3f)\n", "CPU s/frame, detection", t["detect"].get<double>(),
        t["features"].get<double>(), t["scoring"].get<double>(), t["pose3dps"].get<double>());
  }
  if (j.contains("cells_per_frame")) {
    const json& c = j["cells_per_frame"];
    add("%-22s %8.0f of %.0f (%.1f %%), levels %.1f of %.0f\n", "feature cells/frame",
        c["feature_cells_computed"].get<double>(), c["feature_cells"].get<double>(),
        100 * c["features_fraction"].get<double>(), c["levels_computed"].get<double>(), c["levels"].get<double>());
    add("%-22s %8.0f of %.0f (%.1f %%); scored %.1f %%\n", "evaluated cells/frame",
        c["score_cells_evaluated"].get<double>(), c["score_cells"].get<double>(),
        100 * c["evaluated_fraction"].get<double>(), 100 * c["scored_fraction"].get<double>());
  }
  return s;
}

}  // namespace orpose::train
