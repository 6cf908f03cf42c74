// `orpose experiment temporal`: the experiments of thesis §4.3 on recorded
// sequences with ground truth (the synthetic `seq` preset: 7 sequences, like
// SV-RGBD-Seq, App. A.2), for each part detector named in the config:
//  - Table 4.1: frames, persons and the detector's misdetection rate per
//    sequence;
//  - Fig. 4.5: mean ± std 3D part error per sequence at initialisation
//    (§4.2.1-4.2.2) and after the MRF optimisation (§4.2.3);
//  - Fig. 4.4: mean and max error on one sequence against the initial step
//    size, dense vs sparse sampling, n chosen for a 0.8 m initial radius;
//  - Fig. 4.6: per-part error on one sequence at initialisation, after the
//    optimisation with and without the robust error M (eq. 4.3), next to the
//    per-part misdetection rate;
//  - Table 4.2: uniform noise on the initial positions of one part / of all
//    parts, error before and after;
//  - the TRW-S report of the default run: energy, lower bound and gap per
//    label iteration;
//  - the §4.3.1 grid search of the parameters on one sequence, and Fig. 4.5
//    again with its best setting and with `compare_gamma`.
// Detector "pose3dps" makes blobs from the pipeline's 3DPS candidates
// (blobs.h; the pipeline runs, or comes from its cache, once per sequence);
// "oracle" from the rendered depth and the ground truth (oracle_detector.h,
// the stand-in for the thesis's BPD). The first and last poses come from
// the ground truth, as §4.2 takes them from manual annotation.
// Writes <out>/temporal-ch4.{md,csv,json} and PNG plots, and prints the tables.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "io/recording.h"
#include "io/status.h"
#include "pipeline/registry.h"
#include "stages/temporal/sequence_tracker.h"
#include "stages/temporal/sequence_truth.h"
#include "stages/temporal/temporal_experiment_config.h"
#include "stages/temporal/track_metrics.h"

namespace orpose::temporal {

struct ExperimentSequence {
  std::string label;  // "S1"
  std::string dir;    // the recording folder
  Recording recording;
  SequenceTruth truth;
  std::vector<PersonEndpoints> people;                              // from the ground truth
  std::map<std::string, std::vector<std::vector<Blob>>> blobs;      // per detector
  int num_frames() const { return recording.num_groups(); }
};

// Per-axis uniform noise in [−a, a] on `parts` of every non-fixed frame
// (Table 4.2), deterministic from `seed`.
std::vector<Pose3> AddUniformNoise(const std::vector<Pose3>& track, const std::vector<int>& parts, double a,
                                   bool fixed_last, uint64_t seed);

struct SequenceRun {
  PartErrors initial, optimized;
  std::vector<PersonTrack> tracks;
  double seconds = 0;
};

// Tracks every person of `seq` with `blobs` and `o`; `noise_parts` non-empty
// adds AddUniformNoise(noise_m) to the initialisation; μ (eq. 4.5) comes from
// the given endpoint poses unless `o` sets it (MeanLengthsFromEndpoints); the errors are taken
// over `eval_parts` (empty = all). Persons run on `threads` threads (0 = all
// cores); the result does not depend on it.
SequenceRun RunSequence(const ExperimentSequence& seq, const std::vector<std::vector<Blob>>& blobs,
                        const TrackerOptions& o, const std::vector<int>& noise_parts = {}, double noise_m = 0,
                        uint64_t seed = 0, const std::vector<int>& eval_parts = {}, int threads = 1);

Status RunTemporalExperiments(const TemporalExperimentOptions& options, const StageRegistry& registry);

}  // namespace orpose::temporal
