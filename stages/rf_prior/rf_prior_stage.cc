#include "stages/rf_prior/rf_prior_stage.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>

#include "io/atomic_file.h"
#include "io/digest.h"
#include "io/recording.h"
#include "stages/rf_prior/prior_candidates.h"
#include "stages/rf_prior/prior_model.h"

namespace orpose {
namespace {
namespace fs = std::filesystem;

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The model of `path` whose content digest is `digest`: parsed once per
// process and shared by every shard (a 100-tree x 4-layer model is ~9 MB of
// YAML, ~0.6 s to parse; the forests are only read while predicting, which
// OpenCV itself does from several threads at once).
std::shared_ptr<const rfprior::PriorModel> SharedModel(const std::string& path, const std::string& digest,
                                                       Status* st) {
  static std::mutex mu;
  static std::string cached_digest;
  static std::shared_ptr<const rfprior::PriorModel> cached;
  std::lock_guard<std::mutex> lock(mu);
  if (cached && cached_digest == digest) return cached;
  auto m = std::make_shared<rfprior::PriorModel>();
  *st = rfprior::ReadPriorModel(path, m.get());
  if (!st->ok()) return nullptr;
  cached_digest = digest;
  cached = std::move(m);
  return cached;
}

}  // namespace

bool RfPriorOptions::Check(std::string* why) const {
  if (model.empty()) {
    *why = "model: an RF prior model file is required (orpose train prior writes one)";
    return false;
  }
  if (!rfprior::IsPriorModelPath(model, why)) {
    *why = "model: " + *why;
    return false;
  }
  if (candidates_input.empty()) {
    *why = "candidates_input: the name of the candidates stage is required";
    return false;
  }
  return true;
}

std::string RfPriorFileName(int group) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "frame_%06d.json", group);
  return buf;
}

ShardSummary RfPriorStage::Run(StageContext& ctx, const ShardId& shard) {
  const Recording& rec = ctx.recording();
  int view = -1;
  Status st = SingleViewOf(rec, shard, type(), &view);
  if (!st.ok()) return ShardSummary::Failed(st.message());
  const std::string& camera = rec.calibration().cameras.at(view).name;

  auto t0 = std::chrono::steady_clock::now();
  rfprior::PriorAnnotation note;
  st = DigestFile(options_.model, &note.model_hash);
  if (!st.ok()) return ShardSummary::Failed(st.message());
  const std::shared_ptr<const rfprior::PriorModel> shared = SharedModel(options_.model, note.model_hash, &st);
  if (!st.ok()) return ShardSummary::Failed(st.message());
  const rfprior::PriorModel& model = *shared;
  const int layer = options_.layer > 0 ? options_.layer : model.num_layers();
  if (layer > model.num_layers()) {
    return ShardSummary::Failed("layer " + std::to_string(layer) + ": the model '" + options_.model + "' has " +
                                std::to_string(model.num_layers()) + " auto-context layers");
  }
  note.layer = layer;
  note.threshold = options_.EffectiveThreshold(model.threshold);
  note.input_stage = options_.candidates_input;
  ShardSummary s;
  s.timings_s["model"] = Since(t0);

  const std::vector<std::string> dirs = ctx.InputDirs(options_.candidates_input);
  double t_read = 0, t_predict = 0, t_write = 0;
  for (int g = shard.begin; g < shard.end; ++g) {
    if (ctx.cancelled()) return ShardSummary::Failed("cancelled");
    const std::string name = RfPriorFileName(g);
    const std::string where = camera + " group " + std::to_string(g);
    t0 = std::chrono::steady_clock::now();
    std::string path;
    for (const std::string& dir : dirs) {
      const std::string p = (fs::path(dir) / name).string();
      if (fs::exists(p)) {
        path = p;
        break;
      }
    }
    rfprior::PriorCandidatesFile file;
    if (path.empty()) {
      st = Status::Error("no candidates file '" + name + "' from '" + options_.candidates_input +
                         "' (it reported why" + (dirs.empty() ? "; no input folders" : ", in " + dirs.front()) + ")");
    } else {
      st = rfprior::ReadPriorCandidates(path, &file);
    }
    if (st.ok() && file.camera != camera) {
      st = Status::Error("'" + path + "': camera '" + file.camera + "', expected '" + camera + "'");
    }
    if (st.ok() && file.group != g) {
      st = Status::Error("'" + path + "': group " + std::to_string(file.group) + ", expected " + std::to_string(g));
    }
    t_read += Since(t0);
    if (!st.ok()) {
      s.item_errors.push_back(where + ": " + st.message());
      ctx.Progress(1);
      continue;
    }
    t0 = std::chrono::steady_clock::now();
    cv::Mat base(static_cast<int>(file.candidates.size()), rfprior::kNumBaseFeatures, CV_32F);
    for (size_t i = 0; i < file.candidates.size(); ++i) {
      rfprior::BaseFeatures(file.candidates[i].skeleton, base.ptr<float>(static_cast<int>(i)));
    }
    const std::vector<std::vector<double>> p = rfprior::PredictLayers(model.layers, base);
    t_predict += Since(t0);
    t0 = std::chrono::steady_clock::now();
    int rejected = 0;
    const std::string text = rfprior::AnnotatedCandidatesJson(file, p, note, &rejected);
    st = WriteFileAtomic(ctx.output_dir() + "/" + name, text);
    t_write += Since(t0);
    if (!st.ok()) return ShardSummary::Failed(where + ": " + st.message());
    s.counts["candidates"] += static_cast<int64_t>(file.candidates.size());
    s.counts["rejected"] += rejected;
    s.counts["kept"] += static_cast<int64_t>(file.candidates.size()) - rejected;
    ++s.items_ok;
    ctx.Progress(1);
  }
  s.timings_s["read"] = t_read;
  s.timings_s["predict"] = t_predict;
  s.timings_s["write"] = t_write;
  s.message = std::to_string(s.items_ok) + " frames, " + std::to_string(s.counts["candidates"]) + " candidates, " +
              std::to_string(s.counts["rejected"]) + " rejected (layer " + std::to_string(layer) + ", P < " +
              std::to_string(note.threshold) + "), " + std::to_string(s.item_errors.size()) + " frame errors";
  return s;
}

}  // namespace orpose
