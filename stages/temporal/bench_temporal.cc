// orpose_bench_temporal: the whole chapter-4 tracker (§4.2.1 initialisation
// + the coarse-to-fine MRF optimisation of §4.2.3.4 with the §4.3.1
// parameters, dense L(1, 0.6) shrinking by 20 % to 5 cm) on synthetic
// walkers (synthetic_sequence.h: 30 % misdetection, clutter), for the issue's
// "seconds per 100 frames × persons, and how it grows with sequence length".
// Baseline in the same run: the same schedule with sequential loopy BP
// (BP-S, TrwsOptions weights "bp") instead of TRW-S.
//
//   orpose_bench_temporal [--frames 50,100,200,400] [--persons 3] [--max-iterations 30]
//
// Persons are independent MRFs (§4.2: one connected graph per person), so a
// row with P persons solves P sequences. Times are process CPU seconds.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "stages/temporal/sequence_tracker.h"
#include "stages/temporal/synthetic_sequence.h"

namespace orpose::temporal {
namespace {

double Now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Row {
  double seconds = 0, err_before = 0, err_after = 0, gap_pct = 0;
  int iterations = 0, trws_iterations = 0;
};

double MeanError(const std::vector<Pose3>& track, const std::vector<Eigen::Vector3d>& truth) {
  double sum = 0;
  int n = 0;
  for (size_t f = 1; f + 1 < track.size(); ++f) {
    for (int j = 0; j < kNumJoints; ++j) {
      sum += (track[f][j] - truth[f * kNumJoints + j]).norm();
      ++n;
    }
  }
  return n ? sum / n : 0;
}

Row Run(int frames, int persons, const std::string& weights, int max_iterations) {
  Row r;
  TrackerOptions o;
  o.trws.max_iterations = max_iterations;
  o.trws.weights = weights;
  o.trws.record_history = false;
  for (int p = 0; p < persons; ++p) {
    SyntheticSequenceOptions so;
    so.num_frames = frames;
    so.seed = 1 + p;
    std::vector<Eigen::Vector3d> truth;
    const SequenceMrfInput in = SyntheticSequence(so, &truth);
    PersonEndpoints e;
    e.id = p;
    for (int j = 0; j < kNumJoints; ++j) {
      e.first[j] = truth[j];
      e.last[j] = truth[(frames - 1) * kNumJoints + j];
    }
    const double t0 = Now();
    const PersonTrack t = TrackPerson(e, in.blobs, frames, o);
    r.seconds += Now() - t0;
    r.err_before += MeanError(t.initial, truth) / persons;
    r.err_after += MeanError(t.optimized, truth) / persons;
    r.iterations = static_cast<int>(t.iterations.size());
    for (const IterationReport& it : t.iterations) r.trws_iterations += it.trws_iterations;
    if (!t.iterations.empty() && weights == "trw") {
      const IterationReport& last = t.iterations.back();
      r.gap_pct += 100 * last.gap / std::max(1e-12, std::abs(last.energy)) / persons;
    }
  }
  return r;
}

std::vector<int> ParseList(const char* s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::atoi(item.c_str()));
  return v;
}

}  // namespace
}  // namespace orpose::temporal

int main(int argc, char** argv) {
  using namespace orpose::temporal;
  std::vector<int> frames = {50, 100, 200, 400};
  int persons = 3, max_iterations = 30;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--frames")) frames = ParseList(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--persons")) persons = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--max-iterations")) max_iterations = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: %s [--frames 50,100,200,400] [--persons 3] [--max-iterations 30]\n", argv[0]);
      return 2;
    }
  }
  std::printf("chapter-4 tracker, dense L(1, 0.6) -> 5 cm (12 label iterations), %d TRW-S iterations at most each\n\n",
              max_iterations);
  std::printf("| solver | frames | persons | label its | solver its | CPU s | s per 100 frames x persons | "
              "final gap %% | error before (m) | error after (m) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int f : frames) {
    for (const char* w : {"trw", "bp"}) {
      const Row r = Run(f, persons, w, max_iterations);
      std::printf("| %s | %d | %d | %d | %d | %.2f | %.3f | %s | %.3f | %.3f |\n", std::strcmp(w, "trw") ? "BP-S (baseline)" : "TRW-S",
                  f, persons, r.iterations, r.trws_iterations, r.seconds, r.seconds * 100.0 / (f * persons),
                  std::strcmp(w, "trw") ? "n/a" : std::to_string(r.gap_pct).substr(0, 6).c_str(), r.err_before,
                  r.err_after);
      std::fflush(stdout);
    }
  }
  return 0;
}
