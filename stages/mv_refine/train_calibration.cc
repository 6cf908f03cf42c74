#include "stages/mv_refine/train_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/config_node.h"
#include "io/exr.h"
#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "pipeline/session.h"
#include "stages/fusion/candidates_source.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/mv_refine/confidence.h"
#include "stages/pose3dps/score_maps.h"

namespace orpose::mvrefine {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string FrameExr(int group) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "frame_%06d.exr", group);
  return buf;
}

// FNV-1a over the text: the negatives' seed of one (recording, view, group,
// level), the same on every platform and in any visiting order.
uint64_t SampleSeed(int seed, const std::string& recording, int view, int group, int level) {
  const std::string key =
      std::to_string(seed) + "/" + recording + "/" + std::to_string(view) + "/" + std::to_string(group) + "/" +
      std::to_string(level);
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  return h;
}

// The MVOR image ids of the group's views (camera index -> id), from the
// multi-view frame id ("<id>_<id>_..."), matched by the camera number of
// each view's name (cam<N>). False when the recording's frames carry none.
bool ImageIds(const Recording& rec, int group, int mvor_day, std::map<int, int64_t>* out) {
  static const std::regex cam_re("cam([0-9]{1,2})");
  const std::string mv = MultiviewFrameId(rec, group, mvor_day);
  std::map<int, int64_t> by_number;
  size_t start = 0;
  while (start <= mv.size()) {
    const size_t end = std::min(mv.find('_', start), mv.size());
    const std::string tok = mv.substr(start, end - start);
    if (tok.empty() || tok.find_first_not_of("0123456789") != std::string::npos || tok.size() > 18) return false;
    MvorImageId id;
    const int64_t v = std::stoll(tok);
    if (!DecodeMvorImageId(v, &id)) return false;
    by_number[id.camera] = v;
    start = end + 1;
  }
  out->clear();
  for (int c = 0; c < rec.num_cameras(); ++c) {
    std::smatch m;
    const std::string& name = rec.calibration().cameras[c].name;
    if (!std::regex_match(name, m, cam_re)) return false;
    const auto it = by_number.find(std::stoi(m[1]));
    if (it != by_number.end()) (*out)[c] = it->second;
  }
  return true;
}

// The output folder of the shard of `shards` over (view, group); "" when none.
std::string ShardDirFor(const std::vector<CandidateShard>& shards, int view, int group) {
  for (const CandidateShard& s : shards) {
    if (group < s.shard.begin || group >= s.shard.end) continue;
    if (std::find(s.shard.views.begin(), s.shard.views.end(), view) == s.shard.views.end()) continue;
    return s.dir;
  }
  return "";
}

// Pixel -> cell of a level of scale s (feature_pyramid.h: u = (c + 0.5) cs / s - 0.5).
int CellOf(double x, double scale, int cell_size) {
  return static_cast<int>(std::lround((x + 0.5) * scale / cell_size - 0.5));
}

// Max over the part's mixtures at (r, c) of `level`; NaN when any is not finite
// (part scoring masks every map of a cell together, eval_mask.h).
double MaxOverMixtures(const ScoreMaps& maps, const ScoreLevel& level, int part, int r, int c) {
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < maps.mixtures[part]; ++k) {
    const double s = level.maps[maps.Index(part, k)].at<float>(r, c);
    if (!std::isfinite(s)) return std::nan("");
    best = std::max(best, s);
  }
  return best;
}

struct Fitted {
  bool ok = false;
  PlattFitResult fit;       // as fitted (sampled prior)
  PlattParams written;      // after the class-prior choice
  int positives = 0, negatives = 0;
};

Status Fit(const std::vector<double>& s, const std::vector<int>& y, bool balanced, const std::string& what,
           Fitted* out) {
  Fitted f;
  for (int l : y) (l ? f.positives : f.negatives)++;
  Status st = FitPlatt(s, y, PlattFitOptions(), &f.fit);
  if (!st.ok()) return st.Prepend(what);
  f.written = f.fit.params;
  // P = 1 / (1 + exp(A s + B)): logit P = -(A s + B); removing the sampled
  // prior log(N+/N-) from the logit adds it to B.
  if (balanced) f.written.B += std::log(static_cast<double>(f.positives) / f.negatives);
  f.ok = true;
  *out = f;
  return Status::Ok();
}

json ReliabilityJson(const std::vector<double>& p, const std::vector<int>& y, int bins, bool class_weighted) {
  double wpos = 1, wneg = 1;
  if (class_weighted) {
    double np = 0, nn = 0;
    for (int l : y) (l ? np : nn) += 1;
    wpos = np > 0 ? 1 / np : 0;
    wneg = nn > 0 ? 1 / nn : 0;
  }
  std::vector<double> w(bins, 0), wp(bins, 0), wy(bins, 0);
  std::vector<int> n(bins, 0);
  for (size_t i = 0; i < p.size(); ++i) {
    const int b = std::min(bins - 1, std::max(0, static_cast<int>(p[i] * bins)));
    const double wi = y[i] ? wpos : wneg;
    w[b] += wi;
    wp[b] += wi * p[i];
    wy[b] += wi * y[i];
    ++n[b];
  }
  json rows = json::array();
  for (int b = 0; b < bins; ++b) {
    rows.push_back({{"bin", {static_cast<double>(b) / bins, static_cast<double>(b + 1) / bins}},
                    {"samples", n[b]},
                    {"mean_predicted", w[b] > 0 ? json(wp[b] / w[b]) : json(nullptr)},
                    {"observed", w[b] > 0 ? json(wy[b] / w[b]) : json(nullptr)}});
  }
  return rows;
}

double MeanNll(const std::vector<double>& p, const std::vector<int>& y) {
  if (p.empty()) return std::nan("");
  double s = 0;
  for (size_t i = 0; i < p.size(); ++i) s -= std::log(std::max(1e-300, y[i] ? p[i] : 1 - p[i]));
  return s / p.size();
}

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

void TrainCalibrationOptions::Describe(OptionsDescriber& d) {
  d.Field("pipeline", &pipeline, "pipeline config with the part scoring and depth stages (run once per recording)")
      .Path();
  d.Field("dataset", &dataset, "folder of the recordings (the synthetic generator's --out, or MVOR)").Path();
  d.Field("train", &train, "recording folders under `dataset` to fit on");
  d.Field("heldout", &heldout, "recording folders under `dataset` to check the fit on (optional)");
  d.Field("annotations", &annotations, "MVOR-style ground truth; empty = <dataset>/annotations.json").Path();
  d.Field("platt", &platt, "the Platt calibration to write (orpose.platt, stages/mv_refine/platt.h)").Path();
  d.Field("lengths", &lengths, "the mean part lengths to write (orpose.part_lengths, part_lengths.h)").Path();
  d.Field("report", &report, "report stem: <report>.json and <report>.md; empty = <platt> minus .json + .report")
      .Path();
  d.Field("scores_stage", &scores_stage, "the pipeline's instance writing score maps (part_scoring's contract)");
  d.Field("depth_stage", &depth_stage, "the pipeline's instance writing depth.Z (depth_decode)");
  d.Field("threads", &threads, "pipeline worker threads (0 = all cores); results do not depend on it").Min(0);
  d.Field("mvor_day", &mvor_day, "day number of the MVOR image ids; 0 = from each recording name (day<D>)").Min(0);
  d.Field("model_height_px", &model_height_px,
          "a person's height in pixels in the level the templates were trained at (train parts' "
          "model.model_height_px)")
      .Range(1, 10000);
  d.Field("reference_height_m", &reference_height_m, "the metric height standing for a person (train parts')")
      .Range(0.5, 3);
  d.Field("level_window", &level_window,
          "positives: max over the matched level and this many levels either side (0: the level mv_refine reads)")
      .Range(0, 1);
  d.Field("margin_cells", &margin_cells, "negatives: cells farther than this (Chebyshev) from every labelled joint")
      .Range(0, 50);
  d.Field("negatives_per_frame", &negatives_per_frame,
          "negative cells drawn per view-frame (each gives one sample per joint)")
      .Range(1, 100000);
  d.Field("seed", &seed, "seed of the negative sampling");
  d.Field("min_joint_positives", &min_joint_positives,
          "a joint gets its own (A, B) with at least this many positives, else the global pair")
      .Min(1);
  d.Field("class_prior", &class_prior,
          "balanced: B without the sampled positive:negative ratio (P = 0.5 at equal likelihood); sampled: as "
          "fitted")
      .OneOf({"balanced", "sampled"});
  d.Field("lengths_estimator", &lengths_estimator,
          "part lengths over the training 3D poses: median (robust to mislabelled joints) or mean")
      .OneOf({"median", "mean"});
  d.Field("reliability_bins", &reliability_bins, "bins of predicted probability in the report").Range(2, 100);
}

bool TrainCalibrationOptions::Check(std::string* why) const {
  if (pipeline.empty() || dataset.empty() || platt.empty() || lengths.empty()) {
    *why = "pipeline, dataset, platt and lengths are required";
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
  if (scores_stage.empty() || depth_stage.empty()) {
    *why = "scores_stage and depth_stage name pipeline instances and may not be empty";
    return false;
  }
  if (platt == lengths) {
    *why = "platt and lengths are the same file '" + platt + "'";
    return false;
  }
  return true;
}

Status LoadTrainCalibrationOptions(const std::string& path, const std::vector<std::string>& overrides,
                                   TrainCalibrationOptions* out) {
  ConfigNode root;
  ORPOSE_RETURN_IF_ERROR(LoadConfigFile(path, &root));
  for (const std::string& o : overrides) ORPOSE_RETURN_IF_ERROR(ApplyOverride(o, &root));
  TrainCalibrationOptions o;
  ORPOSE_RETURN_IF_ERROR(ReadOptions(root, "", &o));
  if (o.annotations.empty()) o.annotations = (fs::path(o.dataset) / "annotations.json").string();
  if (o.report.empty()) {
    std::string stem = o.platt;
    if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0) stem.resize(stem.size() - 5);
    o.report = stem + ".report";
  }
  *out = std::move(o);
  return Status::Ok();
}

void CalibrationSamples::Append(const CalibrationSamples& b) {
  for (int j = 0; j < kNumJoints; ++j) {
    scores[j].insert(scores[j].end(), b.scores[j].begin(), b.scores[j].end());
    labels[j].insert(labels[j].end(), b.labels[j].begin(), b.labels[j].end());
    positives[j] += b.positives[j];
    negatives[j] += b.negatives[j];
  }
  recordings.insert(recordings.end(), b.recordings.begin(), b.recordings.end());
  view_frames += b.view_frames;
  persons += b.persons;
  persons_without_level += b.persons_without_level;
  positives_not_evaluated += b.positives_not_evaluated;
  negatives_not_evaluated += b.negatives_not_evaluated;
}

Status CollectCalibrationSamples(const TrainCalibrationOptions& o, const StageRegistry& registry,
                                 const MvorAnnotations& ann, const std::string& recording_dir,
                                 CalibrationSamples* out) {
  std::unique_ptr<Session> session;
  std::vector<CandidateShard> score_shards, depth_shards;
  Status st =
      RunCandidatesStage(o.pipeline, recording_dir, o.scores_stage, o.threads, registry, &session, &score_shards);
  if (!st.ok()) return st.Prepend("scores_stage '" + o.scores_stage + "'");
  const std::string scores_type = session->type(session->graph().Find(o.scores_stage));
  st = RunCandidatesStage(o.pipeline, recording_dir, o.depth_stage, o.threads, registry, &session, &depth_shards);
  if (!st.ok()) return st.Prepend("depth_stage '" + o.depth_stage + "'");
  const Recording& rec = session->recording();
  CalibrationSamples s;
  s.recordings.push_back(rec.info().name);
  int score_files = 0;
  for (int g = 0; g < rec.num_groups(); ++g) {
    std::map<int, int64_t> ids;
    if (!ImageIds(rec, g, o.mvor_day, &ids)) {
      return Status::Error("recording '" + recording_dir + "', group " + std::to_string(g) +
                           ": no MVOR image id (frame id '" + MultiviewFrameId(rec, g, o.mvor_day) +
                           "'; cameras must be cam<N>, frame stems numeric, and the day from mvor_day or a "
                           "day<D> recording name)");
    }
    for (const auto& [v, image] : ids) {
      if (!rec.Frame(g, v) || !ann.FindImage(image)) continue;  // no frame, or an image without ground truth
      const std::string sdir = ShardDirFor(score_shards, v, g), ddir = ShardDirFor(depth_shards, v, g);
      if (sdir.empty() || ddir.empty()) continue;  // outside the pipeline's selection
      const std::string score_path = sdir + "/" + FrameExr(g), depth_path = ddir + "/" + FrameExr(g);
      if (!fs::exists(score_path) || !fs::exists(depth_path)) continue;  // the stage reported an item error
      ScoreMaps maps;
      st = ReadScoreMapsExr(score_path, &maps);
      if (!st.ok()) {
        return st.Prepend("scores_stage '" + o.scores_stage + "' (type " + scores_type +
                          ") must write score maps (stages/pose3dps/score_maps.h)");
      }
      ++score_files;
      ExrImage depth;
      st = ReadExr(depth_path, &depth, {"depth.Z"});
      if (!st.ok()) return st.Prepend("depth_stage '" + o.depth_stage + "'");
      const cv::Mat& Zmap = depth.channels[0].data;
      const CameraCalibration& cam = rec.calibration().cameras.at(v);
      std::array<int, kNumJoints> part;
      part.fill(-1);
      for (size_t p = 0; p < maps.joints.size(); ++p) {
        const int j = JointIndex(maps.joints[p]);
        if (j >= 0) part[j] = static_cast<int>(p);
      }
      const std::vector<int> in_image = ann.PersonsInImage(image);
      ++s.view_frames;
      // Per matched level: the posed persons there.
      std::map<int, std::vector<int>> persons_at;
      for (int pi : in_image) {
        const MvorPerson2D& person = ann.persons2d[pi];
        if (person.only_bbox) continue;
        // The person's depth: median of the filtered depth at its labelled
        // joints (training_data.cc ExtractPositives, the same rule).
        std::vector<float> zs;
        for (const Keypoint2D& k : person.keypoints) {
          if (k.v <= 0) continue;
          const int u = static_cast<int>(std::lround(k.x)), y = static_cast<int>(std::lround(k.y));
          if (u < 0 || y < 0 || u >= Zmap.cols || y >= Zmap.rows) continue;
          const float z = Zmap.at<float>(y, u);
          if (std::isfinite(z) && z > 0) zs.push_back(z);
        }
        if (zs.size() < 2) {
          ++s.persons_without_level;
          continue;
        }
        std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
        const double Z = zs[zs.size() / 2];
        const double target = o.model_height_px * Z / (cam.K(1, 1) * o.reference_height_m);
        const int level = NearestLevel(maps, target);
        persons_at[level].push_back(pi);
        ++s.persons;
        // Positives: the visible joints at their cells.
        for (int j = 0; j < kNumJoints; ++j) {
          const Keypoint2D& k = person.keypoints[j];
          if (k.v != 2 || part[j] < 0) continue;
          double best = std::nan("");
          const int lo = std::max(0, level - o.level_window);
          const int hi = std::min(static_cast<int>(maps.levels.size()) - 1, level + o.level_window);
          for (int l = lo; l <= hi; ++l) {
            const ScoreLevel& lv = maps.levels[l];
            const int r = CellOf(k.y, lv.scale, maps.cell_size), c = CellOf(k.x, lv.scale, maps.cell_size);
            if (r < 0 || c < 0 || r >= lv.rows || c >= lv.cols) continue;
            const double sc = MaxOverMixtures(maps, lv, part[j], r, c);
            if (std::isfinite(sc) && !(sc <= best)) best = sc;
          }
          if (!std::isfinite(best)) {
            ++s.positives_not_evaluated;
            continue;
          }
          s.scores[j].push_back(best);
          s.labels[j].push_back(1);
          ++s.positives[j];
        }
      }
      if (persons_at.empty()) continue;
      // Negatives, per matched level.
      const int per_level = std::max(1, o.negatives_per_frame / static_cast<int>(persons_at.size()));
      for (const auto& [level, unused] : persons_at) {
        const ScoreLevel& lv = maps.levels[level];
        std::vector<char> excluded(static_cast<size_t>(lv.rows) * lv.cols, 0);
        for (int pi : in_image) {
          const MvorPerson2D& person = ann.persons2d[pi];
          if (person.only_bbox) {
            // An unposed person is not background: its box is left out.
            const int c0 = CellOf(person.bbox[0], lv.scale, maps.cell_size);
            const int r0 = CellOf(person.bbox[1], lv.scale, maps.cell_size);
            const int c1 = CellOf(person.bbox[0] + person.bbox[2], lv.scale, maps.cell_size);
            const int r1 = CellOf(person.bbox[1] + person.bbox[3], lv.scale, maps.cell_size);
            for (int r = std::max(0, r0); r <= std::min(lv.rows - 1, r1); ++r)
              for (int c = std::max(0, c0); c <= std::min(lv.cols - 1, c1); ++c) excluded[r * lv.cols + c] = 1;
            continue;
          }
          for (const Keypoint2D& k : person.keypoints) {
            if (k.v <= 0) continue;
            const int r = CellOf(k.y, lv.scale, maps.cell_size), c = CellOf(k.x, lv.scale, maps.cell_size);
            for (int rr = std::max(0, r - o.margin_cells); rr <= std::min(lv.rows - 1, r + o.margin_cells); ++rr)
              for (int cc = std::max(0, c - o.margin_cells); cc <= std::min(lv.cols - 1, c + o.margin_cells); ++cc)
                excluded[rr * lv.cols + cc] = 1;
          }
        }
        std::vector<int> eligible;
        const cv::Mat& first = lv.maps.front();
        for (int r = 0; r < lv.rows; ++r) {
          for (int c = 0; c < lv.cols; ++c) {
            if (excluded[r * lv.cols + c]) continue;
            if (!std::isfinite(first.at<float>(r, c))) {
              ++s.negatives_not_evaluated;
              continue;
            }
            eligible.push_back(r * lv.cols + c);
          }
        }
        std::mt19937_64 rng(SampleSeed(o.seed, rec.info().name, v, g, level));
        const int n = std::min<int>(per_level, static_cast<int>(eligible.size()));
        for (int i = 0; i < n; ++i) {
          // Partial Fisher-Yates: the first n of a uniform permutation.
          const int k = i + static_cast<int>(rng() % static_cast<uint64_t>(eligible.size() - i));
          std::swap(eligible[i], eligible[k]);
          const int r = eligible[i] / lv.cols, c = eligible[i] % lv.cols;
          for (int j = 0; j < kNumJoints; ++j) {
            if (part[j] < 0) continue;
            const double sc = MaxOverMixtures(maps, lv, part[j], r, c);
            if (!std::isfinite(sc)) continue;
            s.scores[j].push_back(sc);
            s.labels[j].push_back(0);
            ++s.negatives[j];
          }
        }
      }
    }
  }
  if (score_files == 0) {
    return Status::Error("scores_stage '" + o.scores_stage + "' (type " + scores_type + ") in '" + o.pipeline +
                         "' wrote no score maps (frame_<group>.exr) for an annotated view-frame of '" +
                         recording_dir + "' (is it the part scoring instance? are the frames annotated in '" +
                         o.annotations + "'?)");
  }
  out->Append(s);
  return Status::Ok();
}

Status CollectPoses3D(const MvorAnnotations& ann, const Recording& rec, int mvor_day,
                      std::vector<fusion::Joints3>* poses) {
  std::map<std::string, std::vector<const MvorPerson3D*>> by_frame;
  for (const MvorPerson3D& p : ann.persons3d) by_frame[p.multiview_id].push_back(&p);
  for (int g = 0; g < rec.num_groups(); ++g) {
    const auto it = by_frame.find(MultiviewFrameId(rec, g, mvor_day));
    if (it == by_frame.end()) continue;
    for (const MvorPerson3D* p : it->second) {
      fusion::Joints3 j = fusion::MissingJoints();
      for (int k = 0; k < kNumJoints; ++k)
        if (p->joints[k].v > 0) j[k] = p->joints[k].position;  // camera-1 frame: lengths do not care
      poses->push_back(j);
    }
  }
  return Status::Ok();
}

double RocAuc(const std::vector<double>& scores, const std::vector<int>& labels) {
  std::vector<size_t> order(scores.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] < scores[b]; });
  // Mann-Whitney U from mid-ranks.
  double rank_sum = 0, np = 0, nn = 0;
  for (size_t i = 0; i < order.size();) {
    size_t k = i;
    while (k < order.size() && scores[order[k]] == scores[order[i]]) ++k;
    const double mid = 0.5 * (i + 1 + k);  // ranks i+1..k
    for (size_t t = i; t < k; ++t) {
      if (labels[order[t]]) rank_sum += mid, ++np;
      else ++nn;
    }
    i = k;
  }
  if (np == 0 || nn == 0) return std::nan("");
  return (rank_sum - np * (np + 1) / 2) / (np * nn);
}

Status TrainCalibration(const TrainCalibrationOptions& o, const StageRegistry& registry,
                        TrainCalibrationReport* report) {
  MvorAnnotations ann;
  Status st = ReadMvorAnnotations(o.annotations, &ann);
  if (!st.ok()) return st.Prepend("annotations");
  // Every recording is checked before any pipeline runs.
  auto dir_of = [&](const std::string& name) { return (fs::path(o.dataset) / name).lexically_normal().string(); };
  for (const auto& [field, names] : {std::pair<const char*, const std::vector<std::string>*>{"train", &o.train},
                                     {"heldout", &o.heldout}}) {
    for (size_t i = 0; i < names->size(); ++i) {
      const std::string dir = dir_of((*names)[i]);
      if (!fs::exists(fs::path(dir) / "recording.yaml")) {
        return Status::Error("field '" + std::string(field) + "[" + std::to_string(i) + "]': '" + (*names)[i] +
                             "': no recording at '" + dir + "' (no recording.yaml; dataset '" + o.dataset + "')");
      }
    }
  }
  const bool balanced = o.class_prior == "balanced";
  CalibrationSamples train, held;
  std::vector<fusion::Joints3> poses;
  for (const std::string& name : o.train) {
    const auto t0 = std::chrono::steady_clock::now();
    ORPOSE_RETURN_IF_ERROR(CollectCalibrationSamples(o, registry, ann, dir_of(name), &train));
    Recording rec;
    ORPOSE_RETURN_IF_ERROR(Recording::Open(dir_of(name), &rec));
    ORPOSE_RETURN_IF_ERROR(CollectPoses3D(ann, rec, o.mvor_day, &poses));
    std::fprintf(stderr, "train calibration: %s: sampled in %.1f s\n", dir_of(name).c_str(), Since(t0));
  }
  for (const std::string& name : o.heldout) {
    ORPOSE_RETURN_IF_ERROR(CollectCalibrationSamples(o, registry, ann, dir_of(name), &held));
  }

  // Platt: the global pair over every joint's samples, then per joint.
  std::vector<double> all_s;
  std::vector<int> all_y;
  for (int j = 0; j < kNumJoints; ++j) {
    all_s.insert(all_s.end(), train.scores[j].begin(), train.scores[j].end());
    all_y.insert(all_y.end(), train.labels[j].begin(), train.labels[j].end());
  }
  int npos = 0;
  for (int l : all_y) npos += l;
  if (npos == 0 || npos == static_cast<int>(all_y.size())) {
    return Status::Error("train: " + std::to_string(npos) + " positive and " +
                         std::to_string(all_y.size() - npos) + " negative samples over " +
                         std::to_string(train.view_frames) + " annotated view-frames (" +
                         std::to_string(train.persons) + " persons with a level, " +
                         std::to_string(train.positives_not_evaluated) +
                         " visible joints on not-evaluated cells): a fit needs both (annotations '" + o.annotations +
                         "')");
  }
  Fitted global;
  ORPOSE_RETURN_IF_ERROR(Fit(all_s, all_y, balanced, "Platt fit over all joints: ", &global));
  std::array<Fitted, kNumJoints> joint_fit;
  PlattCalibration cal, as_fitted;
  cal.global = global.written;
  as_fitted.global = global.fit.params;
  for (int j = 0; j < kNumJoints; ++j) {
    if (train.positives[j] < o.min_joint_positives || train.negatives[j] == 0) continue;
    ORPOSE_RETURN_IF_ERROR(Fit(train.scores[j], train.labels[j], balanced,
                               std::string("Platt fit of ") + kJointNames[j] + ": ", &joint_fit[j]));
    cal.joints[j] = joint_fit[j].written;
    as_fitted.joints[j] = joint_fit[j].fit.params;
    cal.has_joint[j] = as_fitted.has_joint[j] = true;
  }
  std::string recs;
  for (const std::string& r : train.recordings) recs += (recs.empty() ? "" : ", ") + r;
  cal.source = "orpose train calibration: " + std::to_string(npos) + " positives, " +
               std::to_string(all_y.size() - npos) + " negatives from " + recs + " (" + o.scores_stage +
               " of '" + o.pipeline + "'; class_prior " + o.class_prior + ")";

  // Part lengths (eq. 6.5) over the training recordings' 3D ground truth.
  PartLengths lengths;
  if (poses.empty()) {
    return Status::Error("annotations '" + o.annotations +
                         "': field 'annotations3D': no 3D pose of the training recordings' frames (part lengths "
                         "are computed over the training set, §6.2.4.2)");
  }
  st = o.lengths_estimator == "median" ? MedianPartLengths(poses, &lengths) : MeanPartLengths(poses, &lengths);
  if (!st.ok()) return st.Prepend("annotations '" + o.annotations + "'");
  lengths.source = "orpose train calibration: " + o.lengths_estimator + " over " + std::to_string(poses.size()) +
                   " 3D poses of " + recs + " ('" + o.annotations + "')";

  // The report: per joint, pooled, held-out reliability.
  auto probs = [](const PlattCalibration& c, const CalibrationSamples& s, std::vector<double>* p,
                  std::vector<int>* y) {
    for (int j = 0; j < kNumJoints; ++j) {
      for (size_t i = 0; i < s.scores[j].size(); ++i) {
        p->push_back(c.For(j).Probability(s.scores[j][i]));
        y->push_back(s.labels[j][i]);
      }
    }
  };
  auto counts = [](const CalibrationSamples& s) {
    int pos = 0, neg = 0;
    for (int j = 0; j < kNumJoints; ++j) pos += s.positives[j], neg += s.negatives[j];
    return json{{"recordings", s.recordings},
                {"view_frames", s.view_frames},
                {"persons", s.persons},
                {"persons_without_level", s.persons_without_level},
                {"positives", pos},
                {"negatives", neg},
                {"positives_not_evaluated", s.positives_not_evaluated},
                {"cells_not_evaluated", s.negatives_not_evaluated}};
  };
  std::vector<double> tp, hp, hp_fit;
  std::vector<int> ty, hy, hy_fit;
  probs(cal, train, &tp, &ty);
  probs(cal, held, &hp, &hy);
  probs(as_fitted, held, &hp_fit, &hy_fit);
  TrainCalibrationReport r;
  r.train_auc = RocAuc(tp, ty);
  r.heldout_auc = hp.empty() ? std::nan("") : RocAuc(hp, hy);
  json joints = json::object();
  for (int j = 0; j < kNumJoints; ++j) {
    json e = {{"positives", train.positives[j]},
              {"negatives", train.negatives[j]},
              {"own_fit", cal.has_joint[j]},
              {"A", cal.For(j).A},
              {"B", cal.For(j).B},
              {"train_auc", Num(RocAuc(train.scores[j], train.labels[j]))}};
    if (cal.has_joint[j]) {
      e["fitted_B"] = joint_fit[j].fit.params.B;
      e["nll"] = joint_fit[j].fit.neg_log_likelihood;
      e["iterations"] = joint_fit[j].fit.iterations;
      e["converged"] = joint_fit[j].fit.converged;
    }
    if (!held.scores[j].empty()) e["heldout_auc"] = Num(RocAuc(held.scores[j], held.labels[j]));
    joints[kJointNames[j]] = e;
  }
  json rj = {{"format", "orpose.calibration_report"},
             {"version", 1},
             {"platt", o.platt},
             {"lengths", o.lengths},
             {"options",
              {{"scores_stage", o.scores_stage}, {"depth_stage", o.depth_stage},
               {"model_height_px", o.model_height_px}, {"reference_height_m", o.reference_height_m},
               {"level_window", o.level_window}, {"margin_cells", o.margin_cells},
               {"negatives_per_frame", o.negatives_per_frame}, {"seed", o.seed},
               {"min_joint_positives", o.min_joint_positives}, {"class_prior", o.class_prior},
               {"lengths_estimator", o.lengths_estimator}}},
             {"train", counts(train)},
             {"global",
              {{"A", cal.global.A}, {"B", cal.global.B}, {"fitted_B", global.fit.params.B},
               {"nll", global.fit.neg_log_likelihood}, {"nll_per_sample", global.fit.neg_log_likelihood / all_y.size()},
               {"iterations", global.fit.iterations}, {"converged", global.fit.converged},
               {"positives", global.positives}, {"negatives", global.negatives}}},
             {"joints", joints},
             {"train_auc", Num(r.train_auc)},
             {"part_lengths_m", json::object()},
             {"part_lengths_poses", poses.size()}};
  for (int j = 0; j < kNumJoints; ++j)
    if (kTreeParent[j] >= 0) rj["part_lengths_m"][kJointNames[j]] = lengths.to_parent[j];
  if (!o.heldout.empty()) {
    json h = counts(held);
    h["auc"] = Num(r.heldout_auc);
    h["nll_per_sample_as_fitted"] = Num(MeanNll(hp_fit, hy_fit));
    h["reliability_as_fitted"] = ReliabilityJson(hp_fit, hy_fit, o.reliability_bins, false);
    if (balanced) h["reliability_balanced"] = ReliabilityJson(hp, hy, o.reliability_bins, true);
    rj["heldout"] = h;
  } else {
    rj["heldout"] = nullptr;
  }

  // Markdown: the same numbers for a reader.
  char line[512];
  std::string md = "# Part-score calibration (Platt) and part lengths\n\n";
  md += "Fitted by `orpose train calibration` for mv_refine (thesis §6.2.4.2, eq. 6.3 and 6.5).\n\n";
  md += "- Platt file: `" + o.platt + "`\n- part lengths: `" + o.lengths + "`\n- training: " + recs + ", " +
        std::to_string(train.view_frames) + " view-frames, " + std::to_string(global.positives) + " positives, " +
        std::to_string(global.negatives) + " negatives (class_prior " + o.class_prior + ")\n";
  std::snprintf(line, sizeof line,
                "- global: A = %.4f, B = %.4f (fitted B %.4f), NLL %.1f (%.4f per sample), AUC %.3f\n\n",
                cal.global.A, cal.global.B, global.fit.params.B, global.fit.neg_log_likelihood,
                global.fit.neg_log_likelihood / all_y.size(), r.train_auc);
  md += line;
  md += "| joint | positives | negatives | own fit | A | B | train AUC | held-out AUC | length to parent (m) |\n";
  md += "|---|---:|---:|:-:|---:|---:|---:|---:|---:|\n";
  for (int j = 0; j < kNumJoints; ++j) {
    const double ta = RocAuc(train.scores[j], train.labels[j]);
    const double ha = held.scores[j].empty() ? std::nan("") : RocAuc(held.scores[j], held.labels[j]);
    std::snprintf(line, sizeof line, "| %s | %d | %d | %s | %.4f | %.4f | %.3f | %.3f | %s |\n", kJointNames[j],
                  train.positives[j], train.negatives[j], cal.has_joint[j] ? "yes" : "global", cal.For(j).A,
                  cal.For(j).B, ta, ha,
                  kTreeParent[j] >= 0 ? std::to_string(lengths.to_parent[j]).substr(0, 5).c_str() : "-");
    md += line;
  }
  if (!o.heldout.empty()) {
    std::snprintf(line, sizeof line, "\nHeld-out (%zu samples): AUC %.3f, NLL %.4f per sample (as fitted).\n\n",
                  hp_fit.size(), r.heldout_auc, MeanNll(hp_fit, hy_fit));
    md += line;
    auto table = [&](const json& rows, const char* title) {
      md += std::string("Reliability, ") + title +
            ":\n\n| predicted | samples | mean predicted | observed |\n|---|---:|---:|---:|\n";
      for (const json& row : rows) {
        std::snprintf(line, sizeof line, "| %.2f-%.2f | %d |", row["bin"][0].get<double>(), row["bin"][1].get<double>(),
                      row["samples"].get<int>());
        md += line;
        for (const char* k : {"mean_predicted", "observed"}) {
          if (row[k].is_null()) {
            md += " - |";
          } else {
            std::snprintf(line, sizeof line, " %.3f |", row[k].get<double>());
            md += line;
          }
        }
        md += "\n";
      }
      md += "\n";
    };
    table(rj["heldout"]["reliability_as_fitted"], "parameters as fitted (the held-out set sampled as training was)");
    if (balanced) {
      table(rj["heldout"]["reliability_balanced"], "written (balanced) parameters, each class weighted 1 / its count");
    }
  }

  r.platt = o.platt;
  r.lengths = o.lengths;
  r.report_json = o.report + ".json";
  r.report_md = o.report + ".md";
  for (const std::string& p : {o.platt, o.lengths, r.report_json}) {
    const fs::path parent = fs::path(p).parent_path();
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
  }
  ORPOSE_RETURN_IF_ERROR(WritePlattFile(o.platt, cal));
  ORPOSE_RETURN_IF_ERROR(WritePartLengthsFile(o.lengths, lengths));
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(r.report_json, rj.dump(2) + "\n"));
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(r.report_md, md));
  r.calibration = cal;
  r.part_lengths = lengths;
  if (report) *report = std::move(r);
  return Status::Ok();
}

}  // namespace orpose::mvrefine
