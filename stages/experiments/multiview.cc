#include "stages/experiments/multiview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/config_node.h"
#include "pipeline/pipeline_config.h"
#include "pipeline/session.h"
#include "stages/eval/eval3d.h"
#include "stages/eval/eval_reports.h"
#include "stages/eval/ground_truth.h"
#include "stages/eval/plots.h"
#include "stages/eval/skeletons3d_io.h"
#include "stages/eval/tables.h"
#include "stages/fusion/candidates_source.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/mv_refine/train_calibration.h"
#include "stages/rf_prior/train_prior.h"

namespace orpose::experiments {
namespace fs = std::filesystem;
using nlohmann::json;

void MultiviewExperimentOptions::Describe(OptionsDescriber& d) {
  d.Field("pipeline", &pipeline, "pipeline config with the per-view chain and fusion (§6.2.4.1)").Path();
  d.Field("dataset", &dataset, "folder of the recordings (the synthetic generator's --out)").Path();
  d.Field("annotations", &annotations, "MVOR-style ground truth; empty = <dataset>/annotations.json").Path();
  d.Field("recordings", &recordings, "recording folders under `dataset`, in fold order");
  d.Field("folds", &folds, "cross-validation folds (contiguous groups of recordings); 0 = one per recording")
      .Min(0);
  d.Field("frames", &frames, "[begin, end) of frame groups of every recording (end -1 = to the last); [] = all");
  d.Field("prior", &prior, "`orpose train prior` config: forest, auto-context, labels (§6.2.3)").Path();
  d.Field("calibration", &calibration, "`orpose train calibration` config: Platt fit, part lengths (§6.2.4.2)")
      .Path();
  d.Field("candidates_stage", &candidates_stage, "the pipeline's per-view candidates instance");
  d.Field("fusion_stage", &fusion_stage, "the pipeline's fusion instance");
  d.Field("scores_stage", &scores_stage, "the pipeline's part scoring instance (mv_refine's Φconf)");
  d.Field("depth_stage", &depth_stage, "the pipeline's depth_decode instance (mv_refine's Φdepth)");
  d.Field("prior_threshold", &prior_threshold,
          "P(valid) below which rf_prior flags a candidate for (b); negative = the model's own threshold")
      .Range(-1, 1);
  d.Field("lambda_conf", &lambda_conf, "λ1 of mv_refine, eq. 6.2 (thesis §6.3.3: 2)").Range(0, 1e6);
  d.Field("lambda_depth", &lambda_depth, "λ2 of mv_refine, eq. 6.2 (thesis §6.3.3: 0.5); 0 in the w/o Φdepth run")
      .Range(0, 1e6);
  d.Field("mvor_day", &mvor_day, "day of the MVOR frame ids; 0 = from each recording name (_day<D>)").Min(0);
  d.Field("hit_distance", &hit_distance, "3D detection: head and neck both below this, metres (§6.3.3: 0.3)")
      .Range(0.001, 10);
  d.Field("threads", &threads, "pipeline worker threads (0 = all cores); results do not depend on it").Min(0);
  d.Field("out", &out, "output folder (tables, pictures, per-fold models)").Path();
  d.Field("results", &results, "optional folder for a copy of the .md and .png").Path();
}

bool MultiviewExperimentOptions::Check(std::string* why) const {
  if (pipeline.empty() || dataset.empty() || prior.empty() || calibration.empty() || out.empty()) {
    *why = "pipeline, dataset, prior, calibration and out are required";
    return false;
  }
  const int k = folds == 0 ? static_cast<int>(recordings.size()) : folds;
  if (recordings.size() < 2) {
    *why = "recordings: name at least two recording folders (one to hold out, one to train on)";
    return false;
  }
  if (k < 2 || k > static_cast<int>(recordings.size())) {
    *why = "folds: " + std::to_string(k) + " folds need 2 to " + std::to_string(recordings.size()) +
           " (the number of recordings)";
    return false;
  }
  if (std::set<std::string>(recordings.begin(), recordings.end()).size() != recordings.size()) {
    *why = "recordings: a recording is named twice";
    return false;
  }
  if (!frames.empty() &&
      (frames.size() != 2 || frames[0] < 0 || (frames[1] != -1 && frames[1] <= frames[0]))) {
    *why = "frames: expected [] or [begin, end) with 0 <= begin < end (end -1 = to the last)";
    return false;
  }
  for (const std::string* s : {&candidates_stage, &fusion_stage, &scores_stage, &depth_stage}) {
    if (s->empty()) {
      *why = "candidates_stage, fusion_stage, scores_stage, depth_stage: must not be empty";
      return false;
    }
  }
  return true;
}

Status LoadMultiviewExperimentOptions(const std::string& path, const std::vector<std::string>& overrides,
                                      MultiviewExperimentOptions* out) {
  ConfigNode root;
  ORPOSE_RETURN_IF_ERROR(LoadConfigFile(path, &root));
  for (const std::string& o : overrides) ORPOSE_RETURN_IF_ERROR(ApplyOverride(o, &root));
  MultiviewExperimentOptions o;
  ORPOSE_RETURN_IF_ERROR(ReadOptions(root, "", &o));
  if (o.annotations.empty()) o.annotations = (fs::path(o.dataset) / "annotations.json").string();
  for (const std::string& r : o.recordings) {
    const fs::path dir = fs::path(o.dataset) / r;
    if (!fs::exists(dir / "recording.yaml")) {
      return Status::Error("'" + path + "': field 'recordings': no recording '" + r + "' (" +
                           (dir / "recording.yaml").string() + " does not exist)");
    }
  }
  for (const auto& [field, file] : {std::pair<const char*, const std::string*>{"pipeline", &o.pipeline},
                                    {"prior", &o.prior},
                                    {"calibration", &o.calibration},
                                    {"annotations", &o.annotations}}) {
    if (!fs::exists(*file)) {
      return Status::Error("'" + path + "': field '" + field + "': '" + *file + "' does not exist");
    }
  }
  *out = std::move(o);
  return Status::Ok();
}

std::vector<std::vector<std::string>> FoldRecordings(const MultiviewExperimentOptions& o) {
  const int n = static_cast<int>(o.recordings.size());
  const int k = o.folds == 0 ? n : o.folds;
  std::vector<std::vector<std::string>> folds(k);
  // Contiguous groups, the first n % k one recording larger.
  int next = 0;
  for (int f = 0; f < k; ++f) {
    const int size = n / k + (f < n % k ? 1 : 0);
    for (int i = 0; i < size; ++i) folds[f].push_back(o.recordings[next++]);
  }
  return folds;
}

namespace {

std::string Quoted(const std::string& v) {
  std::string out = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string Abs(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

// The variants of §6.3.3 (see the header).
enum Variant { kAll = 0, kPrior, kRefined, kNoDepth, kNumVariants };
constexpr const char* kVariantNames[kNumVariants] = {"(a) fusion, all candidates (no prior)",
                                                     "(b) fusion, prior-kept candidates (initial)",
                                                     "(c) (b) + refinement",
                                                     "(d) (b) + refinement without Φdepth"};
constexpr const char* kVariantIds[kNumVariants] = {"no_prior", "initial", "refined", "no_depth"};

struct Pooled {
  std::vector<eval::GtPerson3D> gt;
  std::array<std::vector<eval::Detection3D>, kNumVariants> dt;
};

// Reads every frame file of `shards` (groups [begin, end) each) into `dt`.
Status ReadShards(const std::vector<CandidateShard>& shards, const eval::EvalGroundTruth& gt,
                  std::vector<eval::Detection3D>* dt) {
  for (const CandidateShard& s : shards) {
    for (int g = s.shard.begin; g < s.shard.end; ++g) {
      const std::string file = (fs::path(s.dir) / FusionFileName(g)).string();
      if (!fs::exists(file)) continue;  // a frame the stage reported as an error: its persons are misses
      std::vector<eval::Detection3D> frame;
      ORPOSE_RETURN_IF_ERROR(eval::ReadDetections3D(file, gt, &frame));
      for (eval::Detection3D& d : frame) {
        d.index = static_cast<int>(dt->size());
        dt->push_back(std::move(d));
      }
    }
  }
  return Status::Ok();
}

std::vector<std::string> FoldOverrides(const MultiviewExperimentOptions& o, const std::string& model,
                                       const std::string& platt, const std::string& lengths) {
  const std::string& cs = o.candidates_stage;
  const std::string& fu = o.fusion_stage;
  std::vector<std::string> v = {
      // (b): the RF prior over the per-view candidates, fusion re-wired to it (§6.2.3, §6.2.4.1).
      "stages.rf_prior.type=rf_prior", "stages.rf_prior.inputs=[" + cs + "]",
      "stages.rf_prior.candidates_input=" + cs, "stages.rf_prior.model=" + Quoted(model),
      "stages.rf_prior.threshold=" + std::to_string(o.prior_threshold),
      "stages." + fu + ".inputs=[rf_prior]", "stages." + fu + ".candidates_input=rf_prior"};
  // (c), (d): the energy refinement of §6.2.4.2 with and without Φdepth.
  for (const auto& [name, lambda_depth] :
       {std::pair<std::string, double>{"mv_refine", o.lambda_depth}, {"mv_refine_nodepth", 0.0}}) {
    const std::string p = "stages." + name + ".";
    for (const std::string& s :
         {p + "type=mv_refine", p + "inputs=[" + fu + ", " + o.scores_stage + ", " + o.depth_stage + "]",
          p + "fusion_input=" + fu, p + "scores_input=" + o.scores_stage, p + "depth_input=" + o.depth_stage,
          p + "platt_file=" + Quoted(platt), p + "lengths_file=" + Quoted(lengths),
          p + "lambda_conf=" + std::to_string(o.lambda_conf), p + "lambda_depth=" + std::to_string(lambda_depth)}) {
      v.push_back(s);
    }
  }
  return v;
}

std::string ViewsLabel(int v) {
  if (v == eval::kAllViews) return "all";
  if (v == 0) return "? views";
  return std::to_string(v) + (v == 1 ? " view" : " views");
}

Status CopyInto(const std::string& file, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  fs::copy_file(file, fs::path(dir) / fs::path(file).filename(), fs::copy_options::overwrite_existing, ec);
  if (ec) return Status::Error("cannot copy '" + file + "' to '" + dir + "': " + ec.message());
  return Status::Ok();
}

}  // namespace

Status RunMultiviewExperiment(const MultiviewExperimentOptions& o, const StageRegistry& registry) {
  // The trainers' configs, read before any work so a bad one fails at once.
  rfprior::TrainPriorOptions prior_base;
  ORPOSE_RETURN_IF_ERROR(rfprior::LoadTrainPriorOptions(o.prior, {}, &prior_base));
  mvrefine::TrainCalibrationOptions calib_base;
  ORPOSE_RETURN_IF_ERROR(mvrefine::LoadTrainCalibrationOptions(o.calibration, {}, &calib_base));
  eval::EvalGroundTruth gt;
  ORPOSE_RETURN_IF_ERROR(eval::ReadEvalGroundTruth(o.annotations, &gt));
  eval::Detection3DOptions det_options;
  det_options.hit_distance = o.hit_distance;

  const std::string out = Abs(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return Status::Error("'" + out + "': cannot create the output folder: " + ec.message());

  const std::vector<std::vector<std::string>> folds = FoldRecordings(o);
  Pooled pooled;
  // Fig. 6.6a: [fold][variant 0 = with flip, 1 = without][layer], percent.
  std::vector<std::array<std::vector<double>, 2>> prior_accuracy;
  std::vector<double> prior_baseline;  // per fold, percent
  json folds_json = json::array();

  for (size_t k = 0; k < folds.size(); ++k) {
    const std::string fold_dir = out + "/fold" + std::to_string(k + 1);
    fs::create_directories(fold_dir, ec);
    std::vector<std::string> train;
    for (size_t j = 0; j < folds.size(); ++j) {
      if (j != k) train.insert(train.end(), folds[j].begin(), folds[j].end());
    }
    std::fprintf(stderr, "experiment multiview: fold %zu/%zu: held out", k + 1, folds.size());
    for (const std::string& r : folds[k]) std::fprintf(stderr, " %s", r.c_str());
    std::fprintf(stderr, "\n");

    // 1. The pipeline with the frame selection, for the trainers (which take a config file).
    const std::string base = fold_dir + "/base.yaml";
    {
      std::string yaml = "# Written by `orpose experiment multiview`: the experiment's pipeline with its frame\n"
                         "# selection (what the trainers run per recording).\ninclude: " +
                         Quoted(Abs(o.pipeline)) + "\n";
      if (!o.frames.empty()) {
        yaml += "select:\n  frames: [" + std::to_string(o.frames[0]) + ", " + std::to_string(o.frames[1]) + "]\n";
      }
      ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(base, yaml));
    }

    // 2. The RF prior of the fold (§6.2.3, §6.3.2).
    rfprior::TrainPriorOptions po = prior_base;
    po.pipeline = base;
    po.dataset = Abs(o.dataset);
    po.annotations = Abs(o.annotations);
    po.train = train;
    po.heldout = folds[k];
    po.model = fold_dir + "/prior.yaml";
    po.candidates_stage = o.candidates_stage;
    po.threads = o.threads;
    po.mvor_day = o.mvor_day;
    std::string why;
    if (!po.Check(&why)) return Status::Error("'" + o.prior + "' for fold " + std::to_string(k + 1) + ": " + why);
    rfprior::TrainPriorReport prior_report;
    ORPOSE_RETURN_IF_ERROR(rfprior::TrainPrior(po, registry, &prior_report));
    std::array<std::vector<double>, 2> acc;
    for (size_t v = 0; v < prior_report.heldout_accuracy.size() && v < 2; ++v) {
      // Variant 0 is the model's `flip`, variant 1 the other (train_prior.h).
      const bool with_flip = v == 0 ? po.flip : !po.flip;
      acc[with_flip ? 0 : 1] = prior_report.heldout_accuracy[v];
    }
    prior_accuracy.push_back(acc);
    // The held-out majority-class accuracy (train_prior.h's eval JSON): what
    // "every candidate spurious" scores, the floor of Fig. 6.6a's accuracies.
    {
      std::string text;
      double baseline = eval::kNaN;
      if (ReadFileToString(prior_report.eval_json, &text).ok()) {
        const json e = json::parse(text, nullptr, false);
        if (e.is_object() && e.contains("heldout_majority_baseline") && e["heldout_majority_baseline"].is_number()) {
          baseline = e["heldout_majority_baseline"].get<double>();
        }
      }
      prior_baseline.push_back(baseline);
    }

    // 3. mv_refine's calibration (§6.2.4.2).
    mvrefine::TrainCalibrationOptions co = calib_base;
    co.pipeline = base;
    co.dataset = Abs(o.dataset);
    co.annotations = Abs(o.annotations);
    co.train = train;
    co.heldout.clear();
    co.platt = fold_dir + "/platt.json";
    co.lengths = fold_dir + "/part-lengths.json";
    co.report = fold_dir + "/calibration.report";
    co.scores_stage = o.scores_stage;
    co.depth_stage = o.depth_stage;
    co.threads = o.threads;
    co.mvor_day = o.mvor_day;
    if (!co.Check(&why)) {
      return Status::Error("'" + o.calibration + "' for fold " + std::to_string(k + 1) + ": " + why);
    }
    mvrefine::TrainCalibrationReport calib_report;
    ORPOSE_RETURN_IF_ERROR(mvrefine::TrainCalibration(co, registry, &calib_report));

    // 4. The held-out recordings through (a)-(d).
    const std::vector<std::string> sets = FoldOverrides(o, po.model, co.platt, co.lengths);
    std::vector<std::string> selection;
    if (!o.frames.empty()) {
      selection.push_back("select.frames=[" + std::to_string(o.frames[0]) + ", " + std::to_string(o.frames[1]) + "]");
    }
    std::vector<std::string> fold_sets = selection;
    fold_sets.insert(fold_sets.end(), sets.begin(), sets.end());
    json fold_json = {{"fold", k + 1}, {"heldout", folds[k]}, {"train", train}, {"prior_model", po.model},
                      {"prior_eval", prior_report.eval_json}, {"platt", co.platt}, {"lengths", co.lengths}};
    for (const std::string& rec : folds[k]) {
      const std::string dir = Abs((fs::path(o.dataset) / rec).string());
      std::unique_ptr<Session> session;
      std::vector<CandidateShard> shards;
      // (a) the base pipeline's fusion of all candidates.
      ORPOSE_RETURN_IF_ERROR(RunCandidatesStage(Abs(o.pipeline), dir, selection, o.fusion_stage, o.threads,
                                                registry, &session, &shards));
      std::set<std::string> frames;
      const Recording& recording = session->recording();
      const int begin = o.frames.empty() ? 0 : o.frames[0];
      const int end = o.frames.empty() || o.frames[1] < 0 ? recording.num_groups()
                                                           : std::min(o.frames[1], recording.num_groups());
      for (int g = begin; g < end; ++g) frames.insert(MultiviewFrameId(recording, g, o.mvor_day));
      ORPOSE_RETURN_IF_ERROR(ReadShards(shards, gt, &pooled.dt[kAll]));
      // (b), (c), (d).
      const std::pair<Variant, std::string> runs[] = {
          {kPrior, o.fusion_stage}, {kRefined, "mv_refine"}, {kNoDepth, "mv_refine_nodepth"}};
      for (const auto& [variant, stage] : runs) {
        ORPOSE_RETURN_IF_ERROR(
            RunCandidatesStage(Abs(o.pipeline), dir, fold_sets, stage, o.threads, registry, &session, &shards));
        ORPOSE_RETURN_IF_ERROR(ReadShards(shards, gt, &pooled.dt[variant]));
      }
      int persons = 0;
      for (const eval::GtPerson3D& p : gt.persons3d) {
        if (frames.count(p.frame)) {
          pooled.gt.push_back(p);
          ++persons;
        }
      }
      fold_json["frames_" + rec] = static_cast<int>(frames.size());
      fold_json["persons_" + rec] = persons;
    }
    folds_json.push_back(fold_json);
  }

  // Evaluation, pooled over the folds (§6.3.3).
  std::array<eval::Detection3DResult, kNumVariants> det;
  std::array<eval::JointErrors3D, kNumVariants> err;
  for (int v = 0; v < kNumVariants; ++v) {
    det[v] = eval::EvaluateDetection3D(pooled.gt, pooled.dt[v], det_options);
    err[v] = eval::EvaluateJointErrors3D(pooled.gt, pooled.dt[v], det[v]);
  }

  std::vector<eval::Table> tables;
  // Table 6.2: by supporting views, initial (b) / refined (c) / w/o Φdepth (d).
  {
    std::set<int> keys;
    for (int v : {kPrior, kRefined, kNoDepth}) {
      for (const auto& [views, rows] : err[v].rows) {
        if (views != eval::kAllViews) keys.insert(views);
      }
    }
    std::vector<int> columns(keys.begin(), keys.end());
    columns.push_back(eval::kAllViews);
    eval::Table t;
    t.id = "table_6_2";
    t.title = "Table 6.2: 3D joint error (cm, mean ± std) by supporting views: initial, after refinement, "
              "refinement without Φdepth";
    t.header = {"Joint"};
    for (int c : columns) {
      for (const char* s : {"initial", "refined", "w/o Φdepth"}) t.header.push_back(ViewsLabel(c) + ": " + s);
    }
    for (int r = 0; r < eval::kNumErrorRows; ++r) {
      std::vector<eval::Cell> row = {eval::TextCell(r == eval::kNumErrorRows - 1 ? "avg†" : eval::kErrorRowNames[r])};
      for (int c : columns) {
        for (int v : {kPrior, kRefined, kNoDepth}) {
          auto it = err[v].rows.find(c);
          if (it == err[v].rows.end()) {
            row.push_back(eval::NumberCell(eval::kNaN, 1));
          } else {
            const eval::ErrorStats& s = it->second[r];
            row.push_back(eval::MeanStdCell(100 * s.mean, 100 * s.std, s.n, 1));
          }
        }
      }
      t.rows.push_back(row);
    }
    std::vector<eval::Cell> count = {eval::TextCell("skeletons")};
    for (int c : columns) {
      for (int v : {kPrior, kRefined, kNoDepth}) {
        auto it = err[v].skeletons.find(c);
        count.push_back(eval::CountCell(it == err[v].skeletons.end() ? 0 : it->second));
      }
    }
    t.rows.push_back(count);
    t.notes.push_back("True positives (head and neck < " + std::to_string(static_cast<int>(100 * o.hit_distance)) +
                      " cm) of the prior-kept fusion, pooled over " + std::to_string(folds.size()) +
                      " held-out folds; Shoulder, Hip, Elbow, Wrist pool left and right; avg† = all joints but "
                      "head and neck (the refinement keeps those fixed, §6.3.3).");
    t.notes.push_back("Refinement: λ1 = " + eval::NumberCell(o.lambda_conf, 2).text +
                      ", λ2 = " + eval::NumberCell(o.lambda_depth, 2).text + " (w/o Φdepth: λ2 = 0).");
    tables.push_back(t);
  }
  // Fig. 6.6b: detection with and without the prior.
  {
    eval::Table t;
    t.id = "detection3d";
    t.title = "Fig. 6.6b: 3D person detection (head and neck < " +
              std::to_string(static_cast<int>(100 * o.hit_distance)) + " cm), pooled over the folds";
    t.header = {"Variant", "AP", "positives", "detections", "TP", "FP"};
    for (int v = 0; v < kNumVariants; ++v) {
      t.rows.push_back({eval::TextCell(kVariantNames[v]), eval::NumberCell(det[v].ap, 3),
                        eval::CountCell(det[v].positives), eval::CountCell(static_cast<long long>(pooled.dt[v].size())),
                        eval::CountCell(det[v].tp), eval::CountCell(det[v].fp)});
    }
    t.notes.push_back(std::to_string(pooled.gt.size()) + " ground-truth persons in the evaluated frames (" +
                      std::to_string(det[kAll].ignored_gt) + " without a labelled head or neck: ignored).");
    tables.push_back(t);
  }
  // Fig. 6.6a: the prior's held-out accuracy per auto-context layer.
  size_t layers = 0;
  for (const auto& a : prior_accuracy) layers = std::max({layers, a[0].size(), a[1].size()});
  std::array<std::vector<double>, 2> mean_accuracy;
  double mean_baseline = eval::kNaN;
  {
    eval::Table t;
    t.id = "fig_6_6a";
    t.title = "Fig. 6.6a: RF prior accuracy (%) on the held-out fold by auto-context layer, with and without flipping";
    t.header = {"Layer", "with flip (mean)", "without flip (mean)"};
    for (size_t k = 0; k < prior_accuracy.size(); ++k) {
      t.header.push_back("fold " + std::to_string(k + 1) + " flip");
      t.header.push_back("fold " + std::to_string(k + 1) + " no flip");
    }
    for (int f = 0; f < 2; ++f) mean_accuracy[f].assign(layers, eval::kNaN);
    for (size_t l = 0; l < layers; ++l) {
      std::vector<eval::Cell> row = {eval::TextCell(std::to_string(l + 1))};
      for (int f = 0; f < 2; ++f) {
        double sum = 0;
        int n = 0;
        for (const auto& a : prior_accuracy) {
          if (l < a[f].size() && std::isfinite(a[f][l])) {
            sum += a[f][l];
            ++n;
          }
        }
        mean_accuracy[f][l] = n > 0 ? sum / n : eval::kNaN;
        row.push_back(eval::NumberCell(mean_accuracy[f][l], 1));
      }
      for (const auto& a : prior_accuracy) {
        for (int f = 0; f < 2; ++f) row.push_back(eval::NumberCell(l < a[f].size() ? a[f][l] : eval::kNaN, 1));
      }
      t.rows.push_back(row);
    }
    t.notes.push_back("Each fold's prior is trained on the other folds' candidates (forest, labels: " + o.prior +
                      "); accuracy of P(valid) >= " + eval::NumberCell(prior_base.threshold, 2).text +
                      " against the PCK labels (alpha " + eval::NumberCell(prior_base.alpha, 2).text + ").");
    double base_sum = 0;
    int base_n = 0;
    for (double b : prior_baseline) {
      if (std::isfinite(b)) {
        base_sum += b;
        ++base_n;
      }
    }
    mean_baseline = base_n > 0 ? base_sum / base_n : eval::kNaN;
    std::vector<eval::Cell> row = {eval::TextCell("majority baseline"), eval::NumberCell(mean_baseline, 1),
                                   eval::NumberCell(mean_baseline, 1)};
    for (double b : prior_baseline) {
      row.push_back(eval::NumberCell(b, 1));
      row.push_back(eval::NumberCell(b, 1));
    }
    t.rows.push_back(row);
    t.notes.push_back("majority baseline: the held-out accuracy of calling every candidate spurious.");
    tables.push_back(t);
  }

  json extra = {{"command", "experiment multiview"},
                {"folds", folds_json},
                {"frames", o.frames},
                {"lambda_conf", o.lambda_conf},
                {"lambda_depth", o.lambda_depth},
                {"hit_distance_m", o.hit_distance}};
  json curves = json::object();
  for (int v = 0; v < kNumVariants; ++v) curves[kVariantIds[v]] = eval::CurveJson(det[v].curve);
  extra["curves"] = curves;
  extra["prior_accuracy"] = json::array();
  for (size_t k = 0; k < prior_accuracy.size(); ++k) {
    extra["prior_accuracy"].push_back({{"flip", prior_accuracy[k][0]},
                                       {"no_flip", prior_accuracy[k][1]},
                                       {"majority_baseline", prior_baseline[k]}});
  }
  ORPOSE_RETURN_IF_ERROR(eval::WriteTables(out + "/multiview", tables, extra));

  eval::LinePlot pr;
  pr.title = "Fig. 6.6b: 3D detection with and without the RF prior";
  pr.x_label = "recall";
  pr.y_label = "precision";
  for (int v : {kAll, kPrior}) {
    eval::Series s;
    s.label = std::string(v == kAll ? "without prior" : "with prior") + " (AP " +
              eval::NumberCell(det[v].ap, 3).text + ")";
    s.x = det[v].curve.recall;
    s.y = det[v].curve.precision;
    pr.series.push_back(s);
  }
  ORPOSE_RETURN_IF_ERROR(eval::WritePlot(out + "/fig-6-6b.png", pr));

  eval::LinePlot acc;
  acc.title = "Fig. 6.6a: RF prior accuracy (fold mean)";
  acc.x_label = "auto-context layer";
  acc.y_label = "accuracy (%)";
  acc.x_min = 1;
  acc.x_max = std::max<double>(2, static_cast<double>(layers));
  double lo = 100;
  for (int f = 0; f < 2; ++f) {
    eval::Series s;
    s.label = f == 0 ? "with flipping" : "without flipping";
    for (size_t l = 0; l < layers; ++l) {
      if (!std::isfinite(mean_accuracy[f][l])) continue;
      s.x.push_back(static_cast<double>(l + 1));
      s.y.push_back(mean_accuracy[f][l]);
      lo = std::min(lo, mean_accuracy[f][l]);
    }
    if (!s.x.empty()) acc.series.push_back(s);
  }
  if (std::isfinite(mean_baseline) && layers > 0) {
    eval::Series s;
    s.label = "majority baseline";
    s.x = {1.0, static_cast<double>(std::max<size_t>(2, layers))};
    s.y = {mean_baseline, mean_baseline};
    lo = std::min(lo, mean_baseline);
    acc.series.push_back(s);
  }
  acc.y_min = std::max(0.0, std::floor(lo) - 1);
  acc.y_max = 100;
  ORPOSE_RETURN_IF_ERROR(eval::WritePlot(out + "/fig-6-6a.png", acc));

  std::fputs(eval::FormatText(tables).c_str(), stdout);
  if (!o.results.empty()) {
    for (const char* f : {"/multiview.md", "/fig-6-6a.png", "/fig-6-6b.png"}) {
      ORPOSE_RETURN_IF_ERROR(CopyInto(out + f, Abs(o.results)));
    }
  }
  return Status::Ok();
}

}  // namespace orpose::experiments
