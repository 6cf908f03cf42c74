#include "stages/train/trainer.h"

#include <algorithm>
#include <atomic>
#include <cstdarg>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>
#include <unordered_set>

#include "io/atomic_file.h"
#include "io/digest.h"
#include "io/options.h"
#include "stages/pose3dps/model.h"
#include "stages/pose3dps/model_io.h"
#include "stages/train/dual_qp.h"
#include "stages/train/examples.h"
#include "stages/train/heldout.h"
#include "stages/train/mining.h"
#include "stages/train/mixtures.h"
#include "stages/train/training_data.h"
#include "stages/train/weight_layout.h"

namespace orpose::train {
namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double PeakRssMb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return 0;
}

void Log(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void Log(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::fprintf(stderr, "train: ");
  std::vfprintf(stderr, fmt, ap);
  std::fprintf(stderr, "\n");
  std::fflush(stderr);
  va_end(ap);
}

// Runs f(i) for i in [0, n) on `threads` threads; f must write only its own slot.
template <class F>
void ParallelFor(int n, int threads, F&& f) {
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < n; i = next++) f(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

// A progress line every few seconds for long loops.
class Ticker {
 public:
  Ticker(std::string what, int total) : what_(std::move(what)), total_(total), start_(Now()), last_(start_) {}
  void Tick() {
    const int done = ++done_;
    const double t = Now();
    std::lock_guard<std::mutex> lock(mu_);
    if (t - last_ < 10 && done != total_) return;
    last_ = t;
    const double rate = done / std::max(t - start_, 1e-9);
    Log("%s %d/%d (%.1f/s, ETA %.0f s)", what_.c_str(), done, total_, rate, (total_ - done) / std::max(rate, 1e-9));
  }

 private:
  std::string what_;
  int total_;
  std::atomic<int> done_{0};
  double start_, last_;
  std::mutex mu_;
};

std::vector<int> Sample(std::vector<int> items, int count, uint64_t seed) {
  if (count <= 0 || count >= static_cast<int>(items.size())) return items;
  std::mt19937_64 rng(seed);
  std::shuffle(items.begin(), items.end(), rng);
  items.resize(count);
  std::sort(items.begin(), items.end());
  return items;
}

// ---- the checkpoint ----------------------------------------------------------

struct TrainState {
  int step = 0;  // completed steps: 1 = parts, then joint rounds, then latent rounds
  std::vector<std::vector<int>> labels;
  std::vector<MinedNegative> cache;
};

template <class T>
void Put(std::string* s, const T& v) {
  s->append(reinterpret_cast<const char*>(&v), sizeof v);
}

Status SaveState(const std::string& dir, const TrainState& st, const Pose3dpsModel& model, const std::string& key) {
  std::string s = "orpose.train.state/1\n" + key + "\n";
  Put(&s, st.step);
  Put(&s, static_cast<uint64_t>(st.labels.size()));
  for (const auto& l : st.labels) {
    Put(&s, static_cast<uint64_t>(l.size()));
    s.append(reinterpret_cast<const char*>(l.data()), l.size() * sizeof(int));
  }
  Put(&s, static_cast<uint64_t>(st.cache.size()));
  for (const MinedNegative& n : st.cache) {
    Put(&s, n.key);
    Put(&s, n.score);
    Put(&s, static_cast<uint64_t>(n.features.segments.size()));
    s.append(reinterpret_cast<const char*>(n.features.segments.data()),
             n.features.segments.size() * sizeof(SparseVector::Segment));
    Put(&s, static_cast<uint64_t>(n.features.values.size()));
    s.append(reinterpret_cast<const char*>(n.features.values.data()), n.features.values.size() * sizeof(float));
  }
  // Model first, state last: a state file always has its model.
  ORPOSE_RETURN_IF_ERROR(WriteModelJson(dir + "/model_step.json", model));
  return WriteFileAtomic(dir + "/state.bin", s);
}

Status LoadState(const std::string& dir, const std::string& key, TrainState* st, Pose3dpsModel* model) {
  std::string s;
  ORPOSE_RETURN_IF_ERROR(ReadFileToString(dir + "/state.bin", &s));
  const std::string head = "orpose.train.state/1\n" + key + "\n";
  if (s.compare(0, head.size(), head) != 0) return Status::Error(dir + "/state.bin: made by other options");
  size_t at = head.size();
  bool ok = true;
  auto get = [&](void* dst, size_t n) {
    if (!ok || at + n > s.size()) {
      ok = false;
      return;
    }
    std::memcpy(dst, s.data() + at, n);
    at += n;
  };
  uint64_t n = 0;
  get(&st->step, sizeof st->step);
  get(&n, sizeof n);
  st->labels.assign(ok ? n : 0, {});
  for (auto& l : st->labels) {
    uint64_t m = 0;
    get(&m, sizeof m);
    l.resize(ok ? m : 0);
    get(l.data(), l.size() * sizeof(int));
  }
  get(&n, sizeof n);
  st->cache.assign(ok ? n : 0, {});
  for (MinedNegative& neg : st->cache) {
    uint64_t m = 0;
    get(&neg.key, sizeof neg.key);
    get(&neg.score, sizeof neg.score);
    get(&m, sizeof m);
    neg.features.segments.resize(ok ? m : 0);
    get(neg.features.segments.data(), neg.features.segments.size() * sizeof(SparseVector::Segment));
    get(&m, sizeof m);
    neg.features.values.resize(ok ? m : 0);
    get(neg.features.values.data(), neg.features.values.size() * sizeof(float));
  }
  if (!ok) return Status::Error(dir + "/state.bin: truncated");
  return ReadModelJson(dir + "/model_step.json", model);
}

// ---- the steps ---------------------------------------------------------------

void ReportQp(const char* what, const QpReport& r, json* log) {
  const QpPass& last = r.passes.back();
  Log("%s: QP %d passes, primal %.6g, dual %.6g, gap %.3g (%.2f %%)%s, %d support vectors", what,
      last.pass, last.primal, last.dual, last.gap, 100 * last.gap / std::max(last.primal, 1e-12),
      r.converged ? "" : " (pass limit)", last.support_vectors);
  json passes = json::array();
  for (const QpPass& p : r.passes) passes.push_back({p.pass, p.primal, p.dual, p.gap});
  (*log)["qp_passes"] = passes;
  (*log)["qp_converged"] = r.converged;
}

QpOptions MakeQpOptions(const ScheduleOptions& s, uint64_t seed, const char* what) {
  QpOptions q;
  q.gap_tolerance = s.gap_tolerance;
  q.max_passes = s.max_qp_passes;
  q.seed = seed;
  (void)what;
  return q;
}

std::function<void(const QpPass&)> QpProgress(const char* what) {
  auto last = std::make_shared<double>(Now());
  std::string name = what;
  return [last, name](const QpPass& p) {
    if (Now() - *last < 5) return;
    *last = Now();
    Log("%s: QP pass %d, primal %.6g, dual %.6g, gap %.2f %%", name.c_str(), p.pass, p.primal, p.dual,
        100 * p.gap / std::max(p.primal, 1e-12));
  };
}

}  // namespace

Status TrainParts(const TrainPartsOptions& o, TrainSummary* summary) {
  const double t_start = Now();
  std::string why;
  if (!o.CheckForTraining(&why)) return Status::Error(why);
  fs::create_directories(o.workdir);
  if (!fs::path(o.output).parent_path().empty()) fs::create_directories(fs::path(o.output).parent_path());
  json log;
  log["options_yaml"] = ToYaml(OptionsToNode(o));
  json steps = json::array();

  // 0. data -------------------------------------------------------------------
  std::unique_ptr<Dataset> data;
  ORPOSE_RETURN_IF_ERROR(Dataset::Open(o.dataset, &data, o.dataset.recordings));
  std::vector<int> pos_frames, neg_frames, people_frames;
  for (size_t f = 0; f < data->frames().size(); ++f) {
    const FrameEntry& e = data->frames()[f];
    if (!e.poses.empty()) pos_frames.push_back(static_cast<int>(f));
    if (e.boxes.empty()) neg_frames.push_back(static_cast<int>(f));
    if (!e.boxes.empty()) people_frames.push_back(static_cast<int>(f));
  }
  pos_frames = Sample(pos_frames, o.dataset.max_positive_frames, o.seed * 31 + 1);
  neg_frames = Sample(neg_frames, o.dataset.max_negative_frames, o.seed * 31 + 2);
  if (neg_frames.empty()) return Status::Error(data->annotations_path() + ": no frame without people (negatives)");
  if (pos_frames.empty()) return Status::Error(data->annotations_path() + ": no frame with an annotated pose");
  Log("%s: %zu frames with poses, %zu without people, %zu with people", data->annotations_path().c_str(),
      pos_frames.size(), neg_frames.size(), people_frames.size());

  PairwiseType pairwise;
  ParsePairwiseType(o.model.pairwise, &pairwise);
  const bool is3d = IsPsi3D(pairwise);
  const StateSpaceOptions state_options;  // pose3dps' defaults: the same states as inference
  // The prepared data's key: everything that shapes positives and windows.
  Hasher prep_hash;
  prep_hash.Add(data->annotations_path());
  prep_hash.Add(CanonicalOptions(o.dataset));
  prep_hash.Add(CanonicalOptions(o.features));
  prep_hash.Add(std::to_string(o.model.filter_cells) + " " + std::to_string(o.model.model_height_px) + " " +
                   std::to_string(o.model.reference_height_m) + " " + std::to_string(o.schedule.part_negatives) +
                   " " + std::to_string(o.seed));
  for (int f : pos_frames) prep_hash.Add(std::to_string(data->frames()[f].image_id));
  for (int f : neg_frames) prep_hash.Add(std::to_string(data->frames()[f].image_id));
  const std::string prep_key = prep_hash.Hex();
  const std::string prep_path = o.workdir + "/prepared.bin";
  std::vector<PositiveExample> positives;
  std::vector<std::vector<float>> windows;
  double t0 = Now();
  if (!ReadPositives(prep_path, prep_key, &positives, &windows).ok()) {
    const int flips = o.dataset.flip ? 2 : 1;
    const int n = static_cast<int>(pos_frames.size()) * flips;
    std::vector<std::vector<PositiveExample>> per(n);
    std::vector<Status> errors(n);
    Ticker tick("positives: frames", n);
    ParallelFor(n, o.threads, [&](int i) {
      const int f = pos_frames[i / flips];
      LoadedFrame frame;
      FeaturePyramid pyr;
      errors[i] = LoadFrame(*data, data->frames()[f], i % flips == 1, &frame);
      if (errors[i].ok()) errors[i] = FramePyramid(frame, o.features, &pyr);
      if (errors[i].ok()) {
        per[i] = ExtractPositives(frame, pyr, o.model, o.dataset.min_joints, state_options);
        for (PositiveExample& e : per[i]) e.frame = f;
      }
      tick.Tick();
    });
    int bad = 0;
    for (int i = 0; i < n; ++i) {
      if (!errors[i].ok()) {
        if (bad++ < 5) Log("skipped a frame: %s", errors[i].message().c_str());
        continue;
      }
      for (PositiveExample& e : per[i]) positives.push_back(std::move(e));
    }
    // Random windows: part_negatives of them over the frames without people
    // (each a negative for every part and mixture in stage 1).
    const int nw = o.schedule.part_negatives;
    const std::vector<int> wframes = Sample(neg_frames, std::min<int>(nw, 50), o.seed * 31 + 3);
    std::vector<std::vector<std::vector<float>>> wper(wframes.size());
    ParallelFor(static_cast<int>(wframes.size()), o.threads, [&](int i) {
      LoadedFrame frame;
      FeaturePyramid pyr;
      if (!LoadFrame(*data, data->frames()[wframes[i]], false, &frame).ok()) return;
      if (!FramePyramid(frame, o.features, &pyr).ok()) return;
      std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<uint64_t>(i));
      const int count = nw / static_cast<int>(wframes.size()) + (i < nw % static_cast<int>(wframes.size()));
      for (int w = 0; w < count; ++w) {
        const FeatureLevel& level = pyr.levels[rng() % pyr.levels.size()];
        std::vector<float> patch;
        ExtractPatch(level, static_cast<int>(rng() % level.rows()), static_cast<int>(rng() % level.cols()),
                     o.model.filter_cells, o.model.filter_cells, &patch);
        wper[i].push_back(std::move(patch));
      }
    });
    for (auto& w : wper) {
      for (auto& p : w) windows.push_back(std::move(p));
    }
    ORPOSE_RETURN_IF_ERROR(WritePositives(prep_path, prep_key, positives, windows));
    Log("prepared %zu positives and %zu random windows in %.1f s (%d frames skipped)", positives.size(),
        windows.size(), Now() - t0, bad);
  } else {
    Log("prepared data from %s: %zu positives, %zu windows", prep_path.c_str(), positives.size(), windows.size());
  }
  if (is3d) {  // 3D terms need a depth at every joint's cell (state_space.h's fallback included)
    const size_t before = positives.size();
    positives.erase(std::remove_if(positives.begin(), positives.end(),
                                   [](const PositiveExample& e) { return !e.has_3d(); }),
                    positives.end());
    if (positives.size() < before) Log("%zu positives without depth at a joint left out", before - positives.size());
  }
  if (positives.empty()) return Status::Error("no positive example could be taken from the data");
  const int D = static_cast<int>(positives[0].patches.size()) / (kNumJoints * o.model.filter_cells * o.model.filter_cells);
  log["positives"] = positives.size();
  log["random_windows"] = windows.size();

  // The descriptor names and dims as the adapter reports them.
  std::vector<std::string> descriptors;
  for (const features::DescriptorBlock& b : features::MakeLayout(o.features).blocks) {
    if (b.name != "trunc") descriptors.push_back(b.name);
  }

  // 1. mixtures and the parts alone -------------------------------------------
  const std::vector<int> parents = MvorTreeParents();
  MixtureAssignment mix;
  ORPOSE_RETURN_IF_ERROR(ClusterMixtures(positives, parents, o.model.mixtures, o.model.cluster_space == "3d",
                                         static_cast<uint64_t>(o.seed), &mix));
  Pose3dpsModel model = MakeModelShape(positives, mix, parents, o.model, descriptors, D, o.features.cell_size);
  model.name = o.name;
  const WeightLayout layout(model);
  Log("model: %d joints x %d mixtures, %s, %d-dim cells, %d weights", model.num_parts(), o.model.mixtures,
      o.model.pairwise.c_str(), D, layout.size());

  const std::string state_key = prep_key + " " + CanonicalOptions(o.model) + " " + CanonicalOptions(o.schedule);
  TrainState state;
  state.labels = mix.labels;
  {
    TrainState saved;
    Pose3dpsModel saved_model;
    if (LoadState(o.workdir, state_key, &saved, &saved_model).ok()) {
      state = std::move(saved);
      model = saved_model;
      Log("resuming after step %d from %s", state.step, o.workdir.c_str());
    }
  }
  const int total_steps = 1 + o.schedule.joint_rounds + o.schedule.latent_rounds;
  const double C = o.schedule.C;
  if (state.step < 1) {
    t0 = Now();
    DualQp qp(layout.upper_bound());
    for (size_t e = 0; e < positives.size(); ++e) {
      for (int j = 0; j < model.num_parts(); ++j) {
        const float* patch = positives[e].patches.data() + static_cast<size_t>(j) * layout.filter_size(j);
        qp.Add(qp.AddGroup(C), PartFeatures(layout, j, state.labels[e][j], patch));
      }
    }
    for (const std::vector<float>& w : windows) {
      for (int j = 0; j < model.num_parts(); ++j) {
        const int g = qp.AddGroup(C);
        for (int k = 0; k < model.parts[j].num_mixtures(); ++k) {
          SparseVector z = PartFeatures(layout, j, k, w.data());
          for (float& v : z.values) v = -v;
          qp.Add(g, std::move(z));
        }
      }
    }
    Log("step 1/%d: parts alone: %d constraints (%.0f MB)", total_steps, qp.num_constraints(), qp.bytes() / 1e6);
    const QpReport r = qp.Solve(MakeQpOptions(o.schedule, o.seed * 17 + 1, "parts"), QpProgress("parts"));
    json s;
    s["step"] = "parts";
    ReportQp("step 1 (parts)", r, &s);
    layout.ToModel(qp.v(), &model);
    state.step = 1;
    ORPOSE_RETURN_IF_ERROR(SaveState(o.workdir, state, model, state_key));
    s["seconds"] = Now() - t0;
    steps.push_back(s);
  }

  // 2-3. joint rounds with fixed, then latent mixtures -------------------------
  MiningOptions mining;
  mining.infer.detection.threshold = o.schedule.mining_threshold;
  // FMP mines every root location above -1 (no NMS): the QP must push the
  // whole negative image below the margin, not only its few best boxes.
  mining.infer.detection.nms_overlap = o.schedule.mining_nms;
  mining.infer.detection.max_candidates = std::max(1000, o.schedule.negatives_per_frame);
  mining.infer.states = state_options;
  mining.infer.threads = 1;
  mining.keep = o.schedule.negatives_per_frame;
  mining.away_overlap = o.schedule.away_overlap;
  for (int step = state.step + 1; step <= total_steps; ++step) {
    if (o.stop_after_step > 0 && state.step >= o.stop_after_step) {
      Log("stopping after step %d as asked (stop_after_step); a rerun resumes", state.step);
      return Status::Ok();
    }
    t0 = Now();
    const bool latent = step > 1 + o.schedule.joint_rounds;
    json s;
    s["step"] = latent ? "latent" : "joint";
    char what[64];
    std::snprintf(what, sizeof what, "step %d/%d (%s)", step, total_steps, latent ? "latent" : "joint");
    if (latent) {  // relabel: the model's best mixtures at the annotated positions
      int changed = 0;
      std::vector<std::vector<int>> next(positives.size());
      ParallelFor(static_cast<int>(positives.size()), o.threads,
                  [&](int e) { next[e] = BestMixtures(model, positives[e]); });
      for (size_t e = 0; e < positives.size(); ++e) {
        for (int j = 0; j < model.num_parts(); ++j) changed += next[e][j] != state.labels[e][j];
      }
      state.labels = std::move(next);
      Log("%s: relabelled mixtures, %d of %zu joint labels changed", what, changed,
          positives.size() * model.num_parts());
      s["labels_changed"] = changed;
    }
    // Mining: frames without people, and frames with people away from them.
    std::vector<int> frames = Sample(neg_frames, o.schedule.mine_negative_frames, o.seed * 1009 + step);
    const std::vector<int> with = Sample(people_frames, o.schedule.mine_positive_frames, o.seed * 2003 + step);
    frames.insert(frames.end(), with.begin(), with.end());
    std::vector<std::vector<MinedNegative>> found(frames.size());
    {
      Ticker tick(std::string(what) + ": mining frames", static_cast<int>(frames.size()));
      const TemplateScorer scorer(model, kDefaultScoringMethod);  // the round's model, shared by the threads
      ParallelFor(static_cast<int>(frames.size()), o.threads, [&](int i) {
        LoadedFrame frame;
        if (LoadFrame(*data, data->frames()[frames[i]], false, &frame).ok()) {
          const Status st = MineFrame(scorer, model, layout, frame, o.features, static_cast<uint64_t>(frames[i]) + 1,
                                      mining, &found[i]);
          if (!st.ok()) Log("mining skipped a frame: %s", st.message().c_str());
        }
        tick.Tick();
      });
    }
    std::unordered_set<uint64_t> have;
    for (const MinedNegative& n : state.cache) have.insert(n.key);
    int added = 0;
    for (auto& per : found) {
      for (MinedNegative& n : per) {
        if (!have.insert(n.key).second) continue;
        state.cache.push_back(std::move(n));
        ++added;
      }
    }
    s["mined_frames"] = frames.size();
    s["new_negatives"] = added;
    // The QP over positives (current labels) and the whole cache.
    DualQp qp(layout.upper_bound());
    for (size_t e = 0; e < positives.size(); ++e) {
      qp.Add(qp.AddGroup(C), PositiveFeatures(model, layout, positives[e], state.labels[e]));
    }
    const int first_negative = qp.num_groups();
    for (const MinedNegative& n : state.cache) {
      SparseVector z = n.features;
      for (float& v : z.values) v = -v;
      qp.Add(qp.AddGroup(C), std::move(z));
    }
    Log("%s: %d new hard negatives, cache %zu (%.0f MB), %zu positives", what, added, state.cache.size(),
        qp.bytes() / 1e6, positives.size());
    const QpReport r = qp.Solve(MakeQpOptions(o.schedule, o.seed * 17 + step, what), QpProgress(what));
    ReportQp(what, r, &s);
    layout.ToModel(qp.v(), &model);
    // Cache cap: drop easy negatives (alpha 0, score below -1) when over it.
    if (qp.bytes() > static_cast<int64_t>(o.schedule.cache_mb) * 1000000) {
      std::vector<char> keep(state.cache.size(), 1);
      for (int j = 0; j < qp.num_constraints(); ++j) {
        const int g = qp.group_of(j);
        if (g < first_negative) continue;
        const size_t n = static_cast<size_t>(g - first_negative);
        if (qp.alpha(j) == 0 && state.cache[n].features.Dot(qp.v()) < -1) keep[n] = 0;
      }
      size_t w = 0;
      for (size_t n = 0; n < state.cache.size(); ++n) {
        if (keep[n]) state.cache[w++] = std::move(state.cache[n]);
      }
      Log("%s: cache over %d MB: dropped %zu easy negatives", what, o.schedule.cache_mb, state.cache.size() - w);
      state.cache.resize(w);
    }
    state.step = step;
    ORPOSE_RETURN_IF_ERROR(SaveState(o.workdir, state, model, state_key));
    s["cache"] = state.cache.size();
    s["seconds"] = Now() - t0;
    steps.push_back(s);
    Log("%s: done in %.1f s", what, Now() - t0);
  }

  // The model's per-edge geometry and file ---------------------------------------
  ORPOSE_RETURN_IF_ERROR(model.Validate());
  ORPOSE_RETURN_IF_ERROR(WriteModelJson(o.output, model));
  const std::string stem = o.output.size() > 5 && o.output.substr(o.output.size() - 5) == ".json"
                               ? o.output.substr(0, o.output.size() - 5)
                               : o.output;
  log["steps"] = steps;
  log["model_hash"] = ModelHash(model);
  log["seconds"] = Now() - t_start;
  log["peak_rss_mb"] = PeakRssMb();
  log["negatives"] = state.cache.size();
  Log("wrote %s (%d positives, %zu negatives, %.1f s, peak %.0f MB)", o.output.c_str(), static_cast<int>(positives.size()),
      state.cache.size(), Now() - t_start, PeakRssMb());

  if (!o.evaluation.recordings.empty()) {
    json eval;
    ORPOSE_RETURN_IF_ERROR(EvaluateHeldOut(model, o, stem + ".results.json", &eval));
    ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(stem + ".eval.json", eval.dump(2) + "\n"));
    log["evaluation"] = eval;
  }
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(stem + ".train.json", log.dump(2) + "\n"));
  if (summary) {
    summary->positives = static_cast<int>(positives.size());
    summary->negatives = static_cast<int>(state.cache.size());
    summary->seconds = Now() - t_start;
    summary->peak_rss_mb = PeakRssMb();
  }
  return Status::Ok();
}

}  // namespace orpose::train
