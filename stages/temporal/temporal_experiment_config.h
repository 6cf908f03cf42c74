// The config of `orpose experiment temporal` (configs/experiments/
// temporal-ch4.yaml): the thesis's chapter-4 experiments (§4.3) over a set
// of recorded sequences. Strict like every config: unknown keys, wrong types
// and out-of-range values are errors with file:line.
#pragma once

#include <string>
#include <vector>

#include "io/options.h"
#include "io/status.h"
#include "stages/temporal/blobs.h"
#include "stages/temporal/oracle_detector.h"
#include "stages/temporal/sequence_mrf.h"
#include "stages/temporal/sequence_tracker.h"
#include "stages/temporal/trws.h"

namespace orpose::temporal {

// Fig. 4.4: mean and max error against the initial step size, dense vs sparse.
struct SamplingSweepOptions {
  int sequence = 1;  // index into `sequences` (1-based, S1 = the first)
  std::vector<double> steps = {0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
  double radius_m = 0.8;  // n = max(1, round(radius_m / s)): "the initial 3D space ... has a radius of 0.8 meter"
  int max_dense_labels = 729;  // dense L(n, s) above this many labels is skipped (TRW-S is O(L²) per edge)

  void Describe(OptionsDescriber& d) {
    d.Field("sequence", &sequence, "the sequence (1-based position in `sequences`), S1 in the thesis").Min(1);
    d.Field("steps", &steps, "initial step sizes s (metres)");
    d.Field("radius_m", &radius_m, "initial search radius n*s the sample count n is chosen for").Range(0.01, 5);
    d.Field("max_dense_labels", &max_dense_labels, "skip dense label sets larger than this").Min(1);
  }
  bool Check(std::string* why) const;
};

// Fig. 4.6: per-part error with and without the robust error M.
struct RobustErrorOptions {
  int sequence = 2;  // S2 in the thesis
  void Describe(OptionsDescriber& d) {
    d.Field("sequence", &sequence, "the sequence (1-based position in `sequences`), S2 in the thesis").Min(1);
  }
};

// Table 4.2: uniform noise on the initial positions of one part or all parts.
struct NoisyInitOptions {
  std::vector<int> sequences = {1, 2, 3};  // S1-S3 in the thesis
  double noise_m = 0.5;                    // "a uniform distribution with a magnitude of 50 centimeters"
  std::string part = "right_hip";          // the single-part case
  int64_t seed = 7;

  void Describe(OptionsDescriber& d) {
    d.Field("sequences", &sequences, "the sequences (1-based positions in `sequences`)");
    d.Field("noise_m", &noise_m, "per-axis uniform noise in [-noise_m, noise_m] on the initial positions").Range(0, 5);
    d.Field("part", &part, "the part of the single-part case (MVOR joint name)");
    d.Field("seed", &seed, "random seed of the noise");
  }
  bool Check(std::string* why) const;
};

// §4.3.1: the parameters "determined using grid search over a complete
// sequence (S1)"; Fig. 4.5 gets a column with the best of the grid.
struct GridSearchOptions {
  int sequence = 1;
  std::vector<double> lambda = {1, 3, 10};  // λk = λt
  std::vector<double> alpha = {0.1, 0.2};
  std::vector<double> beta = {5};
  std::vector<double> gamma = {1.01, 1.5, 2, 3};

  void Describe(OptionsDescriber& d) {
    d.Field("sequence", &sequence, "the sequence searched on (1-based position in `sequences`), S1 in the thesis")
        .Min(1);
    d.Field("lambda", &lambda, "values of lambda_k = lambda_t (eq. 4.1); empty = no grid search");
    d.Field("alpha", &alpha, "values of alpha (eq. 4.3)");
    d.Field("beta", &beta, "values of beta (eq. 4.2)");
    d.Field("gamma", &gamma, "values of gamma (eq. 4.4), each > 1");
  }
  bool Check(std::string* why) const;
};

struct TemporalExperimentOptions {
  std::string pipeline;   // pipeline config with a pose3dps stage (configs/experiments/seq-temporal.yaml)
  std::string dataset;    // the generator's output: annotations.json and <recording dirs>
  std::vector<std::string> sequences;  // recording folders under `dataset`, S1, S2, ... in this order
  std::string annotations;             // MVOR-style ground truth; default <dataset>/annotations.json
  std::string out;                     // results folder
  std::vector<std::string> detectors = {"pose3dps", "oracle"};
  std::string candidates_stage = "pose3dps";  // the pipeline instance with the per-view candidates
  int threads = 0;                            // pipeline and tracker threads (0 = all cores)
  // Fig. 4.5 also with this γ (0 = not): with §4.2.1's normalisation the
  // most confident blob of a part has Conf = 1, so eq. 4.4's factor
  // (γ − Conf) is 0.01 at the thesis's γ = 1.01 and that blob hardly pulls
  // (M(0.01 d) ≈ 0.01 d² at α = 0.1: 0.0025 at 50 cm, against λk = 3 per
  // metre of part-length error); γ = 2 keeps the factor in [1, 2).
  double compare_gamma = 2.0;
  double misdetection_distance_m = 0.2;       // a part is detected when a blob of it lies this close
  BlobOptions blobs;                           // detector "pose3dps": candidates -> blobs
  OracleDetectorOptions oracle;                // detector "oracle": oracle_detector.h
  double theta_m = 0.4;
  TemporalEnergyParams energy;
  ScheduleOptions schedule;
  TrwsOptions trws;
  SamplingSweepOptions sampling_sweep;
  RobustErrorOptions robust_error;
  NoisyInitOptions noisy_init;
  GridSearchOptions grid_search;

  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;
  TrackerOptions Tracker() const;  // the default setting every experiment varies
};

// Reads `path` with `overrides` ("key.path=value") applied; paths resolve
// against the file that set them.
Status LoadTemporalExperimentOptions(const std::string& path, const std::vector<std::string>& overrides,
                                     TemporalExperimentOptions* out);

}  // namespace orpose::temporal
