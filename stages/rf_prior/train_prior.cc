#include "stages/rf_prior/train_prior.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/config_node.h"
#include "io/mvor_annotations.h"
#include "pipeline/pipeline_config.h"
#include "pipeline/runner.h"
#include "pipeline/session.h"
#include "stages/eval/plots.h"
#include "stages/eval/prior_accuracy.h"
#include "stages/fusion/candidates_source.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/rf_prior/prior_candidates.h"

namespace orpose::rfprior {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The MVOR image id of `camera` in multi-view frame id `mv` ("<id>_<id>_<id>").
bool ImageIdOf(const std::string& mv, const std::string& camera, int64_t* out) {
  static const std::regex cam_re("cam([0-9]{1,2})");
  std::smatch m;
  if (!std::regex_match(camera, m, cam_re)) return false;
  const int number = std::stoi(m[1]);
  size_t start = 0;
  while (start <= mv.size()) {
    const size_t end = std::min(mv.find('_', start), mv.size());
    const std::string tok = mv.substr(start, end - start);
    if (tok.empty() || tok.find_first_not_of("0123456789") != std::string::npos || tok.size() > 18) return false;
    MvorImageId id;
    const int64_t v = std::stoll(tok);
    if (!DecodeMvorImageId(v, &id)) return false;
    if (id.camera == number) {
      *out = v;
      return true;
    }
    start = end + 1;
  }
  return false;
}

json AccuracyJson(const eval::PriorLayerAccuracy& a) {
  return {{"accuracy", a.accuracy}, {"tp", a.tp}, {"tn", a.tn}, {"fp", a.fp}, {"fn", a.fn}};
}

json SetJson(const CandidateSet& s) {
  const int pos = s.positives();
  return {{"recordings", s.recordings},
          {"frames", s.frames},
          {"candidates", s.candidates.size()},
          {"positives", pos},
          {"negatives", static_cast<int>(s.candidates.size()) - pos},
          {"unlabelled", s.unlabelled}};
}

cv::Mat BaseMatrix(const CandidateSet& s) {
  cv::Mat base(static_cast<int>(s.candidates.size()), kNumBaseFeatures, CV_32F);
  for (size_t i = 0; i < s.candidates.size(); ++i) BaseFeatures(s.candidates[i].skeleton, base.ptr<float>(static_cast<int>(i)));
  return base;
}

}  // namespace

void TrainPriorOptions::Describe(OptionsDescriber& d) {
  d.Field("pipeline", &pipeline, "pipeline config with the per-view candidates stage (run once per recording)")
      .Path();
  d.Field("dataset", &dataset, "folder of the recordings (the synthetic generator's --out, or MVOR)").Path();
  d.Field("train", &train, "recording folders under `dataset` to train on");
  d.Field("heldout", &heldout, "recording folders under `dataset` to evaluate on (optional)");
  d.Field("annotations", &annotations, "MVOR-style ground truth; empty = <dataset>/annotations.json").Path();
  d.Field("model", &model, "the model file to write (.yaml, .yml or .json; also <model>.eval.json, .eval.png)")
      .Path();
  d.Field("candidates_stage", &candidates_stage, "the pipeline's instance with per-view skeleton candidates");
  d.Field("threads", &threads, "pipeline worker threads (0 = all cores); results do not depend on it").Min(0);
  d.Field("mvor_day", &mvor_day, "day number of the MVOR image ids; 0 = from each recording name (_day<D>)").Min(0);
  d.Field("alpha", &alpha, "PCK threshold factor of the labels: head, neck and shoulders within alpha*max(w,h)")
      .Range(0.01, 1);
  d.Field("threshold", &threshold, "P(valid) at or above which a skeleton is kept, for the accuracies").Range(0, 1);
  d.Field("flip", &flip, "augment the training set with left/right flipped skeletons (§6.3.2)");
  d.Field("mirror_axis", &mirror_axis,
          "the flip's mirror in the room frame: y (y -> -y: across the table's long axis, the synthetic room's x), "
          "x (x -> -x), or none (only the side labels swapped)")
      .OneOf({"y", "x", "none"});
  d.Field("compare_flip", &compare_flip, "also train the other flip variant for the held-out comparison (Fig. 6.6a)");
  d.Group("forest", &forest, "every layer's random forest (OpenCV RTrees)");
  d.Group("auto_context", &auto_context, "the auto-context layers (§6.2.3)");
}

bool TrainPriorOptions::Check(std::string* why) const {
  if (pipeline.empty() || dataset.empty() || model.empty()) {
    *why = "pipeline, dataset and model are required";
    return false;
  }
  if (train.empty()) {
    *why = "train: name at least one recording folder";
    return false;
  }
  for (const std::string& h : heldout) {
    if (std::find(train.begin(), train.end(), h) != train.end()) {
      *why = "heldout: '" + h + "' is also a training recording";
      return false;
    }
  }
  if (!IsPriorModelPath(model, why)) {
    *why = "model: " + *why;
    return false;
  }
  if (candidates_stage.empty()) {
    *why = "candidates_stage: required";
    return false;
  }
  return true;
}

Status LoadTrainPriorOptions(const std::string& path, const std::vector<std::string>& overrides,
                             TrainPriorOptions* out) {
  ConfigNode root;
  ORPOSE_RETURN_IF_ERROR(LoadConfigFile(path, &root));
  for (const std::string& o : overrides) ORPOSE_RETURN_IF_ERROR(ApplyOverride(o, &root));
  TrainPriorOptions o;
  ORPOSE_RETURN_IF_ERROR(ReadOptions(root, "", &o));
  if (o.annotations.empty()) o.annotations = (fs::path(o.dataset) / "annotations.json").string();
  *out = std::move(o);
  return Status::Ok();
}

int CandidateSet::positives() const {
  int n = 0;
  for (const LabelledCandidate& c : candidates) n += c.valid;
  return n;
}

Status CollectCandidates(const TrainPriorOptions& o, const StageRegistry& registry, const eval::EvalGroundTruth& gt,
                         const std::string& recording_dir, int block_base, CandidateSet* set) {
  std::unique_ptr<Session> session;
  std::vector<CandidateShard> shards;
  ORPOSE_RETURN_IF_ERROR(
      RunCandidatesStage(o.pipeline, recording_dir, o.candidates_stage, o.threads, registry, &session, &shards));
  std::map<int64_t, std::vector<const eval::GtPerson2D*>> persons;
  for (const eval::GtPerson2D& g : gt.persons) {
    if (g.has_pose) persons[g.image_id].push_back(&g);
  }
  const Recording& rec = session->recording();
  set->recordings.push_back(rec.info().name);
  std::vector<bool> frame_used(rec.num_groups(), false);
  for (const CandidateShard& cs : shards) {
    const ShardId& shard = cs.shard;
    const std::string& dir = cs.dir;
    const std::string& camera = rec.calibration().cameras.at(shard.views.front()).name;
    for (int g = shard.begin; g < shard.end; ++g) {
      const std::string path = dir + "/" + FusionFileName(g);  // frame_<g>.json, as every candidates stage
      if (!fs::exists(path)) continue;  // a frame the stage reported as an error
      PriorCandidatesFile file;
      ORPOSE_RETURN_IF_ERROR(ReadPriorCandidates(path, &file));
      if (file.candidates.empty()) continue;
      const std::string mv = MultiviewFrameId(rec, g, o.mvor_day);
      int64_t image = 0;
      if (!ImageIdOf(mv, camera, &image)) {
        return Status::Error("recording '" + recording_dir + "', group " + std::to_string(g) + ", " + camera +
                             ": no MVOR image id (frame id '" + mv +
                             "'; cameras must be cam<N>, frame stems numeric, and the day from mvor_day or a "
                             "_day<D> recording name)");
      }
      if (!gt.HasImage(image)) {
        set->unlabelled += static_cast<int>(file.candidates.size());
        continue;
      }
      const auto it = persons.find(image);
      static const std::vector<const eval::GtPerson2D*> kNone;
      const std::vector<const eval::GtPerson2D*>& in_image = it == persons.end() ? kNone : it->second;
      for (const PriorCandidate& c : file.candidates) {
        LabelledCandidate l;
        l.recording = rec.info().name;
        l.group = g;
        l.camera = camera;
        l.image_id = image;
        l.block = block_base + g;
        l.skeleton = c.skeleton;
        l.pose = c.pose;
        l.valid = eval::IsValidSkeleton(c.pose, in_image, o.alpha);
        set->candidates.push_back(std::move(l));
      }
      frame_used[g] = true;
    }
  }
  set->frames += static_cast<int>(std::count(frame_used.begin(), frame_used.end(), true));
  return Status::Ok();
}

PriorTrainingData MakeTrainingData(const CandidateSet& set, bool flip, MirrorAxis axis) {
  PriorTrainingData d;
  for (const LabelledCandidate& c : set.candidates) {
    AppendSample(c.skeleton, c.valid, c.block, &d);
    if (flip) AppendSample(FlipSkeleton(c.skeleton, axis), c.valid, c.block, &d);
  }
  return d;
}

namespace {
std::vector<eval::Detection2D> Detections(const CandidateSet& set, const std::vector<std::vector<double>>& p) {
  std::vector<eval::Detection2D> dt;
  for (size_t i = 0; i < set.candidates.size(); ++i) {
    const LabelledCandidate& c = set.candidates[i];
    eval::Detection2D d;
    d.image_id = c.image_id;
    d.score = c.skeleton.score;
    d.pose = c.pose;
    for (const eval::Point2& q : c.pose) d.has_pose = d.has_pose || q.present;
    d.joint_extent = eval::PoseExtent(c.pose);
    d.prior = p[i];
    d.index = static_cast<int>(i);
    dt.push_back(std::move(d));
  }
  return dt;
}
}  // namespace

std::vector<eval::PriorLayerAccuracy> AccuracyByLayer(const eval::EvalGroundTruth& gt, const CandidateSet& set,
                                                      const std::vector<std::vector<double>>& p, double threshold,
                                                      double alpha) {
  if (set.candidates.empty()) return {};
  eval::PriorOptions po;
  po.threshold = threshold;
  po.alpha = alpha;
  return eval::EvaluatePriorAccuracy(gt.PosePersons(), Detections(set, p), po).layers;
}

std::string CocoResultsWithPrior(const CandidateSet& set, const std::vector<std::vector<double>>& p) {
  json out = json::array();
  for (size_t i = 0; i < set.candidates.size(); ++i) {
    const LabelledCandidate& c = set.candidates[i];
    json kp = json::array();
    for (const eval::Point2& q : c.pose) {
      kp.push_back(q.present ? q.x : 0.0);
      kp.push_back(q.present ? q.y : 0.0);
      kp.push_back(q.present ? 2 : 0);
    }
    out.push_back({{"image_id", c.image_id},
                   {"category_id", 1},
                   {"score", c.skeleton.score},
                   {"keypoints", std::move(kp)},
                   {"prior", p[i]}});
  }
  return out.dump(1) + "\n";
}

Status TrainPrior(const TrainPriorOptions& o, const StageRegistry& registry, TrainPriorReport* report) {
  MirrorAxis axis = MirrorAxis::kY;
  ORPOSE_CHECK(ParseMirrorAxis(o.mirror_axis, &axis));
  eval::EvalGroundTruth gt;
  ORPOSE_RETURN_IF_ERROR(eval::ReadEvalGroundTruth(o.annotations, &gt));

  auto collect = [&](const std::vector<std::string>& names, int* block, CandidateSet* set) -> Status {
    for (const std::string& name : names) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::string dir = (fs::path(o.dataset) / name).lexically_normal().string();
      const size_t before = set->candidates.size();
      ORPOSE_RETURN_IF_ERROR(CollectCandidates(o, registry, gt, dir, *block, set));
      *block += 1000000;  // frame ordinals: recordings never share a block
      std::fprintf(stderr, "train prior: %s: %zu labelled candidates in %.1f s\n", dir.c_str(),
                   set->candidates.size() - before, Since(t0));
    }
    return Status::Ok();
  };
  int block = 0;
  CandidateSet train, held;
  ORPOSE_RETURN_IF_ERROR(collect(o.train, &block, &train));
  ORPOSE_RETURN_IF_ERROR(collect(o.heldout, &block, &held));
  if (train.candidates.empty()) return Status::Error("no labelled candidates in the training recordings");
  const int train_pos = train.positives(), train_n = static_cast<int>(train.candidates.size());
  if (train_pos == 0 || train_pos == train_n) {
    return Status::Error(std::to_string(train_pos) + " of the " + std::to_string(train_n) +
                         " labelled training candidates are valid (head, neck and both shoulders correct by PCK "
                         "at alpha " + std::to_string(o.alpha) + "): a prior needs valid and spurious ones");
  }

  struct Variant {
    bool flip = true;
    PriorModel model;
    double seconds = 0;
    int samples = 0;
    std::vector<eval::PriorLayerAccuracy> train_acc, held_acc;
    std::vector<std::vector<double>> held_p;
  };
  std::vector<Variant> variants;
  variants.emplace_back();
  variants.back().flip = o.flip;
  if (o.compare_flip) {
    variants.emplace_back();
    variants.back().flip = !o.flip;
  }
  const cv::Mat train_base = BaseMatrix(train), held_base = BaseMatrix(held);
  for (Variant& v : variants) {
    const auto t0 = std::chrono::steady_clock::now();
    const PriorTrainingData data = MakeTrainingData(train, v.flip, axis);
    v.samples = data.size();
    PriorModel& m = v.model;
    m.flip = v.flip;
    m.mirror_axis = axis;
    m.forest = o.forest;
    m.auto_context = o.auto_context;
    m.threshold = o.threshold;
    Status st = TrainAutoContext(data, o.forest, o.auto_context, &m.layers);
    if (!st.ok()) return st.Prepend(std::string("training the prior (flip ") + (v.flip ? "on" : "off") + ")");
    v.seconds = Since(t0);
    TrainingCounts& t = m.training;
    t.recordings = train.recordings;
    t.frames = train.frames;
    t.candidates = static_cast<int>(train.candidates.size());
    t.positives = train.positives();
    t.negatives = t.candidates - t.positives;
    t.samples = data.size();
    t.unlabelled = train.unlabelled;
    v.train_acc = AccuracyByLayer(gt, train, PredictLayers(m.layers, train_base), o.threshold, o.alpha);
    if (!held.candidates.empty()) {
      v.held_p = PredictLayers(m.layers, held_base);
      v.held_acc = AccuracyByLayer(gt, held, v.held_p, o.threshold, o.alpha);
    }
    std::fprintf(stderr, "train prior: flip %s: %d samples, %d layers in %.1f s; held-out accuracy by layer:",
                 v.flip ? "on" : "off", v.samples, m.num_layers(), v.seconds);
    for (const auto& a : v.held_acc) std::fprintf(stderr, " %.1f", a.accuracy);
    std::fprintf(stderr, "%s\n", v.held_acc.empty() ? " (no held-out recordings)" : "");
  }

  TrainPriorReport r;
  r.model = o.model;
  r.eval_json = o.model + ".eval.json";
  ORPOSE_RETURN_IF_ERROR(WritePriorModel(o.model, variants[0].model));
  const int held_pos = held.positives();
  const int held_n = static_cast<int>(held.candidates.size());
  json variants_json = json::array();
  eval::LinePlot plot;
  plot.title = "RF prior, held-out accuracy (Fig. 6.6a)";
  plot.x_label = "auto-context layer";
  plot.y_label = "accuracy (%)";
  // The plot draws 5 intervals: whole layers on the ticks.
  plot.x_min = 1;
  plot.x_max = 1 + 5 * std::max(1, (o.auto_context.layers - 1 + 4) / 5);
  double lo = 100;
  // Flip on first in the plot and the JSON, whatever the model's variant.
  std::vector<const Variant*> order;
  for (const Variant& v : variants) order.push_back(&v);
  std::sort(order.begin(), order.end(), [](const Variant* a, const Variant* b) { return a->flip > b->flip; });
  for (const Variant* v : order) {
    json layers = json::array();
    eval::Series s;
    s.label = v->flip ? "with flipping" : "without flipping";
    for (int k = 0; k < v->model.num_layers(); ++k) {
      json l = {{"layer", k + 1}, {"train", AccuracyJson(v->train_acc[k])}};
      l["heldout"] = v->held_acc.empty() ? json(nullptr) : AccuracyJson(v->held_acc[k]);
      layers.push_back(l);
      if (!v->held_acc.empty()) {
        s.x.push_back(k + 1);
        s.y.push_back(v->held_acc[k].accuracy);
        lo = std::min(lo, v->held_acc[k].accuracy);
      }
    }
    variants_json.push_back({{"flip", v->flip},
                             {"mirror_axis", o.mirror_axis},
                             {"is_model", v == &variants[0]},
                             {"samples", v->samples},
                             {"train_seconds", v->seconds},
                             {"layers", std::move(layers)}});
    plot.series.push_back(std::move(s));
  }
  json e = {{"format", "orpose.rf_prior_eval"},
            {"version", 1},
            {"model", o.model},
            {"threshold", o.threshold},
            {"alpha", o.alpha},
            {"label", "valid = head, neck, left and right shoulders correct by the thesis's PCK (§6.2.3)"},
            {"forest", {{"trees", o.forest.trees}, {"max_depth", o.forest.max_depth},
                        {"min_sample_count", o.forest.min_sample_count}, {"active_vars", o.forest.active_vars}}},
            {"auto_context", {{"layers", o.auto_context.layers}, {"context", o.auto_context.context},
                              {"folds", o.auto_context.folds}, {"seed", o.auto_context.seed}}},
            {"train", SetJson(train)},
            {"heldout", held_n ? SetJson(held) : json(nullptr)},
            {"heldout_majority_baseline",
             held_n ? json(100.0 * std::max(held_pos, held_n - held_pos) / held_n) : json(nullptr)},
            {"variants", std::move(variants_json)}};
  if (held_n) {
    r.plot = o.model + ".eval.png";
    r.heldout_results = o.model + ".heldout.json";
    // 5 intervals of a round step ending at 100, the lowest point half a step above the axis.
    plot.y_max = 100;
    plot.y_min = 0;
    for (double step : {0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0}) {
      if (100 - 5 * step <= lo - 0.5 * step) {
        plot.y_min = 100 - 5 * step;
        break;
      }
    }
    ORPOSE_RETURN_IF_ERROR(eval::WritePlot(r.plot, plot));
    ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(r.heldout_results, CocoResultsWithPrior(held, variants[0].held_p)));
    e["plot"] = r.plot;
    e["heldout_results"] = r.heldout_results;
    // `orpose eval 3d --alpha` labels as these labels did (default 0.2, the thesis's).
    e["check"] = "orpose eval 3d --gt " + o.annotations + " --prior " + r.heldout_results +
                 " --prior-threshold " + std::to_string(o.threshold) + " --alpha " + std::to_string(o.alpha);
  }
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(r.eval_json, e.dump(2) + "\n"));
  for (const Variant& v : variants) {
    std::vector<double> acc;
    for (const auto& a : v.held_acc) acc.push_back(a.accuracy);
    r.heldout_accuracy.push_back(acc);
  }
  if (report) *report = std::move(r);
  return Status::Ok();
}

}  // namespace orpose::rfprior
