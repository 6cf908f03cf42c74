#include "stages/temporal/temporal_experiments.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "stages/eval/plots.h"
#include "stages/eval/tables.h"
#include "stages/fusion/candidates_reader.h"
#include "stages/fusion/candidates_source.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/pose3dps/parallel.h"

namespace orpose::temporal {
namespace fs = std::filesystem;
using eval::Cell;
using eval::Table;
using nlohmann::json;

namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The pipeline's per-view candidates of one sequence (run, or from the
// cache), as observations per group.
Status CandidateObservations(const TemporalExperimentOptions& o, const StageRegistry& registry,
                             const std::string& recording_dir,
                             std::vector<std::vector<SkeletonObservation>>* frames) {
  std::unique_ptr<Session> session;
  std::vector<CandidateShard> shards;
  ORPOSE_RETURN_IF_ERROR(
      RunCandidatesStage(o.pipeline, recording_dir, o.candidates_stage, o.threads, registry, &session, &shards));
  frames->assign(session->recording().num_groups(), {});
  for (const CandidateShard& cs : shards) {
    const ShardId& shard = cs.shard;
    const std::string& dir = cs.dir;
    for (int g = shard.begin; g < shard.end; ++g) {
      const std::string path = dir + "/" + FusionFileName(g);  // the same frame_<g>.json naming
      if (!fs::exists(path)) continue;  // a frame pose3dps reported as an error
      fusion::CandidatesFile file;
      ORPOSE_RETURN_IF_ERROR(fusion::ReadCandidatesJson(path, shard.views.front(), &file));
      for (const fusion::ViewSkeleton& s : file.skeletons) {
        SkeletonObservation ob;
        ob.score = s.score;
        for (int j = 0; j < kNumJoints; ++j) ob.room[j] = s.room[j];
        (*frames)[g].push_back(ob);
      }
    }
  }
  return Status::Ok();
}

Status LoadSequence(const TemporalExperimentOptions& o, const StageRegistry& registry, const MvorAnnotations& mvor,
                    int index, ExperimentSequence* seq) {
  seq->label = "S" + std::to_string(index + 1);
  seq->dir = (fs::path(o.dataset) / o.sequences[index]).lexically_normal().string();
  ORPOSE_RETURN_IF_ERROR(Recording::Open(seq->dir, &seq->recording));
  ORPOSE_RETURN_IF_ERROR(SequenceTruthFromMvor(mvor, o.annotations, seq->recording, 0, &seq->truth));
  if (seq->truth.frames.empty() || seq->truth.frames.front().empty()) {
    return Status::Error("'" + o.annotations + "': no 3D annotation for the first frame of '" + seq->dir +
                         "' (the experiments take the first and last poses from it, §4.2)");
  }
  seq->people = EndpointsFromTruth(seq->truth, 0, seq->recording.num_groups() - 1);
  for (const std::string& d : o.detectors) {
    auto t0 = std::chrono::steady_clock::now();
    std::vector<std::vector<Blob>> blobs;
    if (d == "pose3dps") {
      std::vector<std::vector<SkeletonObservation>> frames;
      ORPOSE_RETURN_IF_ERROR(CandidateObservations(o, registry, seq->dir, &frames));
      blobs = MakeBlobs(frames, o.blobs);
    } else {
      ORPOSE_RETURN_IF_ERROR(OracleBlobs(seq->truth, seq->recording, o.oracle, &blobs));
    }
    std::fprintf(stderr, "temporal experiments: %s (%s): %s blobs in %.1f s\n", seq->label.c_str(),
                 seq->dir.c_str(), d.c_str(), Since(t0));
    seq->blobs[d] = std::move(blobs);
  }
  return Status::Ok();
}

Cell ErrorCell(const std::vector<double>& v) {
  const MeanStd s = Summarise(v);
  return s.n ? eval::MeanStdCell(s.mean, s.std, static_cast<int>(s.n), 3) : eval::NumberCell(NAN, 3);
}

// 0.2 -> "0.2" (std::to_string prints "0.200000").
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double Max(const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }

}  // namespace

std::vector<Pose3> AddUniformNoise(const std::vector<Pose3>& track, const std::vector<int>& parts, double a,
                                   bool fixed_last, uint64_t seed) {
  std::vector<Pose3> out = track;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-a, a);
  const int n = static_cast<int>(out.size());
  for (int f = 1; f < n; ++f) {
    if (f == n - 1 && fixed_last) break;
    for (int j : parts) {
      const double x = u(rng), y = u(rng), z = u(rng);  // sequenced: argument order is unspecified
      out[f][j] += Eigen::Vector3d(x, y, z);
    }
  }
  return out;
}

SequenceRun RunSequence(const ExperimentSequence& seq, const std::vector<std::vector<Blob>>& blobs,
                        const TrackerOptions& o, const std::vector<int>& noise_parts, double noise_m, uint64_t seed,
                        const std::vector<int>& eval_parts, int threads) {
  SequenceRun run;
  auto t0 = std::chrono::steady_clock::now();
  const int n = seq.num_frames();
  TrackerOptions tracker = o;
  if (tracker.mean_length_m.empty()) tracker.mean_length_m = MeanLengthsFromEndpoints(seq.people, o.root);
  // Persons are independent MRFs (§4.2): tracked in parallel, merged in order.
  run.tracks.resize(seq.people.size());
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ParallelFor(static_cast<int>(seq.people.size()), threads, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const PersonEndpoints& p = seq.people[i];
      std::vector<Pose3> init = InitialTrack(p, blobs, n, tracker);
      if (!noise_parts.empty()) init = AddUniformNoise(init, noise_parts, noise_m, p.fixed_last, seed + p.id);
      run.tracks[i] = TrackPerson(p, blobs, n, tracker, &init);
    }
  });
  for (size_t i = 0; i < seq.people.size(); ++i) {
    const PersonEndpoints& p = seq.people[i];
    run.initial.Append(TrackErrors(run.tracks[i].initial, seq.truth, p.id, true, p.fixed_last, eval_parts));
    run.optimized.Append(TrackErrors(run.tracks[i].optimized, seq.truth, p.id, true, p.fixed_last, eval_parts));
  }
  run.seconds = Since(t0);
  return run;
}

namespace {

struct DetectorResults {
  std::vector<Table> tables;
  json extra = json::object();
};

// An extra "optimised" column of Fig. 4.5: a name and its tracker options.
struct Variant {
  std::string name;        // table column
  std::string plot_name;   // legend
  TrackerOptions options;
};

// Table 4.1 + Fig. 4.5 (+ one column per variant) + the TRW-S report.
void PerSequence(const TemporalExperimentOptions& o, const std::vector<ExperimentSequence>& seqs,
                 const std::string& det, const std::vector<Variant>& variants, DetectorResults* r) {
  const TrackerOptions tracker = o.Tracker();
  Table t;
  t.id = "fig_4_5_" + det;
  t.title = "Fig. 4.5 / Table 4.1 (" + det + " blobs): 3D part error per sequence, metres";
  t.header = {"sequence", "frames", "persons", "misdetection %", "initialisation", "optimised", "reduction %",
              "seconds"};
  for (const Variant& v : variants) t.header.push_back(v.name);
  std::vector<PartErrors> all_variant(variants.size());
  eval::BarPlot plot;
  plot.title = "Fig. 4.5: error per sequence, " + det + " blobs";
  plot.y_label = "mean error (cm)";
  eval::Series before{"initialisation", {}, {}}, after{"optimised, thesis", {}, {}};
  std::vector<eval::Series> after_variant;
  for (const Variant& v : variants) after_variant.push_back({v.plot_name, {}, {}});
  PartErrors all_initial, all_optimized;
  Table report;
  for (const ExperimentSequence& s : seqs) {
    const auto& blobs = s.blobs.at(det);
    const Misdetection mis = MisdetectionRates(blobs, s.truth, o.misdetection_distance_m);
    SequenceRun run = RunSequence(s, blobs, tracker, {}, 0, 0, {}, o.threads);
    const MeanStd a = Summarise(run.initial.All()), b = Summarise(run.optimized.All());
    t.rows.push_back({eval::TextCell(s.label), eval::CountCell(s.num_frames()),
                      eval::CountCell(static_cast<long long>(s.people.size())), eval::NumberCell(100 * mis.all, 1),
                      ErrorCell(run.initial.All()), ErrorCell(run.optimized.All()),
                      eval::NumberCell(a.mean > 0 ? 100 * (a.mean - b.mean) / a.mean : NAN, 1),
                      eval::NumberCell(run.seconds, 1)});
    for (size_t k = 0; k < variants.size(); ++k) {
      const SequenceRun r2 = RunSequence(s, blobs, variants[k].options, {}, 0, 0, {}, o.threads);
      t.rows.back().push_back(ErrorCell(r2.optimized.All()));
      after_variant[k].y.push_back(100 * Summarise(r2.optimized.All()).mean);
      all_variant[k].Append(r2.optimized);
    }
    plot.categories.push_back(s.label);
    before.y.push_back(100 * a.mean);
    after.y.push_back(100 * b.mean);
    all_initial.Append(run.initial);
    all_optimized.Append(run.optimized);
    std::fprintf(stderr, "temporal experiments: %s %s: error %.3f -> %.3f m (%.1f s)\n", det.c_str(),
                 s.label.c_str(), a.mean, b.mean, run.seconds);
    if (&s == &seqs.front() && !run.tracks.empty()) {
      report.id = "trws_" + det;
      report.title = "TRW-S per label iteration (" + det + " blobs, " + s.label + ", person " +
                     std::to_string(run.tracks[0].id) + ")";
      report.header = {"iteration", "step (m)", "labels", "energy", "lower bound", "gap", "gap %", "TRW-S its",
                       "status", "seconds"};
      for (const IterationReport& it : run.tracks[0].iterations) {
        report.rows.push_back({eval::CountCell(it.iteration), eval::NumberCell(it.step_m, 3),
                               eval::CountCell(it.labels), eval::NumberCell(it.energy, 3),
                               eval::NumberCell(it.lower_bound, 3), eval::NumberCell(it.gap, 4),
                               eval::NumberCell(std::abs(it.energy) > 0 ? 100 * it.gap / std::abs(it.energy) : 0, 3),
                               eval::CountCell(it.trws_iterations), eval::TextCell(it.status),
                               eval::NumberCell(it.seconds, 2)});
      }
    }
  }
  t.rows.push_back({eval::TextCell("all"), eval::TextCell(""), eval::TextCell(""), eval::TextCell(""),
                    ErrorCell(all_initial.All()), ErrorCell(all_optimized.All()),
                    eval::NumberCell(100 * (1 - Summarise(all_optimized.All()).mean /
                                                    std::max(1e-12, Summarise(all_initial.All()).mean)),
                                     1),
                    eval::TextCell("")});
  for (const PartErrors& e : all_variant) t.rows.back().push_back(ErrorCell(e.All()));
  t.notes.push_back("Error: mean ± std of the 3D distance to the ground truth over every person, part and frame, "
                    "the fixed first/last frames excluded (§4.3.1). Misdetection: annotated parts with no blob "
                    "within " + Num(o.misdetection_distance_m) + " m (Table 4.1).");
  plot.series = {before, after};
  double y_max = std::max(Max(before.y), Max(after.y));
  for (const eval::Series& v : after_variant) {
    plot.series.push_back(v);
    y_max = std::max(y_max, Max(v.y));
  }
  plot.y_max = y_max * 1.15;
  r->tables.push_back(t);
  if (!report.rows.empty()) r->tables.push_back(report);
  const std::string png = o.out + "/fig-4-5-" + det + ".png";
  Status st = eval::WritePlot(png, plot);
  if (!st.ok()) std::fprintf(stderr, "temporal experiments: %s\n", st.message().c_str());
}

// §4.3.1: "determined using grid search over a complete sequence (S1)":
// λk = λt, α, β, γ over the configured grid on one sequence; the lowest mean
// error wins (ties: the first in grid order).
TrackerOptions GridSearch(const TemporalExperimentOptions& o, const std::vector<ExperimentSequence>& seqs,
                          const std::string& det, DetectorResults* r, std::string* best_name) {
  const GridSearchOptions& g = o.grid_search;
  const ExperimentSequence& s = seqs[g.sequence - 1];
  Table t;
  t.id = "grid_" + det;
  t.title = "Parameter grid search (§4.3.1, " + det + " blobs, " + s.label + "): mean error after optimisation, metres";
  t.header = {"lambda_k = lambda_t", "alpha", "beta", "gamma", "error", "max"};
  TrackerOptions best = o.Tracker();
  double best_err = INFINITY;
  for (double lambda : g.lambda) {
    for (double alpha : g.alpha) {
      for (double beta : g.beta) {
        for (double gamma : g.gamma) {
          TrackerOptions tr = o.Tracker();
          tr.energy.lambda_k = tr.energy.lambda_t = lambda;
          tr.energy.alpha = alpha;
          tr.energy.beta = beta;
          tr.energy.gamma = gamma;
          const std::vector<double> e = RunSequence(s, s.blobs.at(det), tr, {}, 0, 0, {}, o.threads).optimized.All();
          const double mean = Summarise(e).mean;
          t.rows.push_back({eval::NumberCell(lambda, 2), eval::NumberCell(alpha, 2), eval::NumberCell(beta, 1),
                            eval::NumberCell(gamma, 2), eval::NumberCell(mean, 3), eval::NumberCell(Max(e), 3)});
          if (mean < best_err) best_err = mean, best = tr;
        }
      }
    }
  }
  *best_name = "optimised, tuned on " + s.label + " (lambda " + Num(best.energy.lambda_k) + ", alpha " +
               Num(best.energy.alpha) + ", beta " + Num(best.energy.beta) + ", gamma " + Num(best.energy.gamma) + ")";
  t.notes.push_back("Best: " + *best_name + ", mean error " + eval::NumberCell(best_err, 3).text + " m.");
  std::fprintf(stderr, "temporal experiments: %s grid on %s: %s, %.3f m\n", det.c_str(), s.label.c_str(),
               best_name->c_str(), best_err);
  r->tables.push_back(t);
  return best;
}

// Fig. 4.4.
void SamplingSweep(const TemporalExperimentOptions& o, const std::vector<ExperimentSequence>& seqs,
                   const std::string& det, DetectorResults* r) {
  const ExperimentSequence& s = seqs[o.sampling_sweep.sequence - 1];
  Table t;
  t.id = "fig_4_4_" + det;
  t.title = "Fig. 4.4 (" + det + " blobs, " + s.label + "): error against the initial step size s";
  t.header = {"s (m)", "n", "DS labels", "DS mean", "DS max", "SS labels", "SS mean", "SS max", "DS s", "SS s"};
  eval::LinePlot plot;
  plot.title = "Fig. 4.4: dense vs sparse, " + s.label + ", " + det + " blobs";
  plot.x_label = "initial step size s (m)";
  plot.y_label = "error (cm)";
  eval::Series ds_mean{"DS mean", {}, {}}, ss_mean{"SS mean", {}, {}}, ds_max{"DS max", {}, {}},
      ss_max{"SS max", {}, {}};
  double y_max = 0;
  for (double step : o.sampling_sweep.steps) {
    const int n = std::max(1, static_cast<int>(std::lround(o.sampling_sweep.radius_m / step)));
    std::vector<Cell> row = {eval::NumberCell(step, 2), eval::CountCell(n)};
    double secs[2] = {NAN, NAN};
    for (int sparse = 0; sparse < 2; ++sparse) {
      const int labels = sparse ? 1 + 14 * n : (2 * n + 1) * (2 * n + 1) * (2 * n + 1);
      if (!sparse && labels > o.sampling_sweep.max_dense_labels) {
        row.insert(row.end(), {eval::CountCell(labels), eval::TextCell("skipped"), eval::TextCell("skipped")});
        continue;
      }
      TrackerOptions tr = o.Tracker();
      tr.schedule.sampling = sparse ? "sparse" : "dense";
      tr.schedule.samples = n;
      tr.schedule.initial_radius_m = n * step;
      SequenceRun run = RunSequence(s, s.blobs.at(det), tr, {}, 0, 0, {}, o.threads);
      const std::vector<double> e = run.optimized.All();
      const double mean = Summarise(e).mean, mx = Max(e);
      row.insert(row.end(), {eval::CountCell(labels), eval::NumberCell(mean, 3), eval::NumberCell(mx, 3)});
      (sparse ? ss_mean : ds_mean).x.push_back(step);
      (sparse ? ss_mean : ds_mean).y.push_back(100 * mean);
      (sparse ? ss_max : ds_max).x.push_back(step);
      (sparse ? ss_max : ds_max).y.push_back(100 * mx);
      y_max = std::max(y_max, 100 * mx);
      secs[sparse] = run.seconds;
      std::fprintf(stderr, "temporal experiments: %s Fig. 4.4 s=%.2f n=%d %s: mean %.3f max %.3f (%.1f s)\n",
                   det.c_str(), step, n, sparse ? "SS" : "DS", mean, mx, run.seconds);
    }
    row.push_back(eval::NumberCell(secs[0], 1));
    row.push_back(eval::NumberCell(secs[1], 1));
    t.rows.push_back(row);
  }
  t.notes.push_back("n = round(" + Num(o.sampling_sweep.radius_m) +
                    " / s): the initial search radius is about that (§4.3.2); dense sets above " +
                    std::to_string(o.sampling_sweep.max_dense_labels) + " labels are skipped.");
  r->tables.push_back(t);
  plot.series = {ds_mean, ss_mean, ds_max, ss_max};
  plot.x_min = 0;
  plot.x_max = *std::max_element(o.sampling_sweep.steps.begin(), o.sampling_sweep.steps.end()) * 1.05;
  plot.y_min = 0;
  plot.y_max = y_max * 1.1 + 0.1;
  Status st = eval::WritePlot(o.out + "/fig-4-4-" + det + ".png", plot);
  if (!st.ok()) std::fprintf(stderr, "temporal experiments: %s\n", st.message().c_str());
}

// Fig. 4.6.
void RobustError(const TemporalExperimentOptions& o, const std::vector<ExperimentSequence>& seqs,
                 const std::string& det, DetectorResults* r) {
  const ExperimentSequence& s = seqs[o.robust_error.sequence - 1];
  const auto& blobs = s.blobs.at(det);
  TrackerOptions with = o.Tracker(), without = o.Tracker();
  without.robust_error = false;
  const SequenceRun a = RunSequence(s, blobs, with, {}, 0, 0, {}, o.threads);
  const SequenceRun b = RunSequence(s, blobs, without, {}, 0, 0, {}, o.threads);
  const Misdetection mis = MisdetectionRates(blobs, s.truth, o.misdetection_distance_m);
  Table t;
  t.id = "fig_4_6_" + det;
  t.title = "Fig. 4.6 (" + det + " blobs, " + s.label + "): per-part error, metres";
  t.header = {"part", "misdetection %", "initialisation", "optimised (ROEF)", "optimised (no ROEF)"};
  eval::BarPlot plot;
  plot.title = "Fig. 4.6: per-part error, " + s.label + ", " + det + " blobs";
  plot.y_label = "mean error (cm)";
  eval::Series si{"initialisation", {}, {}}, sw{"robust error", {}, {}}, so{"no robust error", {}, {}};
  for (int j = 0; j < kNumJoints; ++j) {
    t.rows.push_back({eval::TextCell(kJointNames[j]), eval::NumberCell(100 * mis.part[j], 1),
                      ErrorCell(a.initial.part[j]), ErrorCell(a.optimized.part[j]), ErrorCell(b.optimized.part[j])});
    plot.categories.push_back(kJointNames[j]);
    si.y.push_back(100 * Summarise(a.initial.part[j]).mean);
    sw.y.push_back(100 * Summarise(a.optimized.part[j]).mean);
    so.y.push_back(100 * Summarise(b.optimized.part[j]).mean);
  }
  t.rows.push_back({eval::TextCell("all"), eval::NumberCell(100 * mis.all, 1), ErrorCell(a.initial.All()),
                    ErrorCell(a.optimized.All()), ErrorCell(b.optimized.All())});
  t.notes.push_back("No ROEF: the data term is C(d) itself instead of M(C(d)) (eq. 4.2-4.3).");
  r->tables.push_back(t);
  plot.series = {si, sw, so};
  plot.y_max = std::max({Max(si.y), Max(sw.y), Max(so.y)}) * 1.15;
  Status st = eval::WritePlot(o.out + "/fig-4-6-" + det + ".png", plot);
  if (!st.ok()) std::fprintf(stderr, "temporal experiments: %s\n", st.message().c_str());
}

// Table 4.2.
void NoisyInit(const TemporalExperimentOptions& o, const std::vector<ExperimentSequence>& seqs,
               const std::string& det, DetectorResults* r) {
  Table t;
  t.id = "table_4_2_" + det;
  t.title = "Table 4.2 (" + det + " blobs): noisy initialisation, error in metres";
  t.header = {"setting", "sequence", "after initialisation", "after optimisation"};
  const int part = JointIndex(o.noisy_init.part);
  std::vector<int> all;
  for (int j = 0; j < kNumJoints; ++j) all.push_back(j);
  for (int k : o.noisy_init.sequences) {
    const ExperimentSequence& s = seqs[k - 1];
    for (int single = 1; single >= 0; --single) {
      const std::vector<int> parts = single ? std::vector<int>{part} : all;
      const SequenceRun run = RunSequence(s, s.blobs.at(det), o.Tracker(), parts, o.noisy_init.noise_m,
                                          static_cast<uint64_t>(o.noisy_init.seed) + 1000 * k, parts, o.threads);
      t.rows.push_back({eval::TextCell(single ? o.noisy_init.part : "all parts"), eval::TextCell(s.label),
                        ErrorCell(run.initial.All()), ErrorCell(run.optimized.All())});
      std::fprintf(stderr, "temporal experiments: %s Table 4.2 %s %s: %.3f -> %.3f m\n", det.c_str(),
                   single ? o.noisy_init.part.c_str() : "all", s.label.c_str(), Summarise(run.initial.All()).mean,
                   Summarise(run.optimized.All()).mean);
    }
  }
  t.notes.push_back("Noise: per-axis uniform in [-" + Num(o.noisy_init.noise_m) + ", " +
                    Num(o.noisy_init.noise_m) +
                    "] m added to the initial positions of every non-fixed frame (§4.3.4); the single-part "
                    "rows are errors of that part only.");
  r->tables.push_back(t);
}

}  // namespace

Status RunTemporalExperiments(const TemporalExperimentOptions& o, const StageRegistry& registry) {
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) return Status::Error("cannot create '" + o.out + "': " + ec.message());
  MvorAnnotations mvor;
  ORPOSE_RETURN_IF_ERROR(ReadMvorAnnotations(o.annotations, &mvor));
  std::vector<ExperimentSequence> seqs(o.sequences.size());
  for (size_t i = 0; i < seqs.size(); ++i) {
    ORPOSE_RETURN_IF_ERROR(LoadSequence(o, registry, mvor, static_cast<int>(i), &seqs[i]));
  }
  std::vector<Table> tables;
  json extra = json::object();
  extra["detectors"] = o.detectors;
  for (const std::string& det : o.detectors) {
    DetectorResults r;
    std::vector<Variant> variants;
    if (o.compare_gamma > 0) {
      Variant v{"optimised, gamma " + Num(o.compare_gamma), "gamma " + Num(o.compare_gamma), o.Tracker()};
      v.options.energy.gamma = o.compare_gamma;
      variants.push_back(v);
    }
    if (!o.grid_search.lambda.empty()) {
      Variant v;
      v.options = GridSearch(o, seqs, det, &r, &v.name);
      v.plot_name = "tuned on " + seqs[o.grid_search.sequence - 1].label;
      variants.push_back(v);
    }
    PerSequence(o, seqs, det, variants, &r);
    RobustError(o, seqs, det, &r);
    NoisyInit(o, seqs, det, &r);
    SamplingSweep(o, seqs, det, &r);
    tables.insert(tables.end(), r.tables.begin(), r.tables.end());
  }
  std::printf("%s", eval::FormatText(tables).c_str());
  return eval::WriteTables(o.out + "/temporal-ch4", tables, extra);
}

}  // namespace orpose::temporal
