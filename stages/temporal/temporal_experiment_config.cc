#include "stages/temporal/temporal_experiment_config.h"

#include <filesystem>

#include "io/config_node.h"
#include "io/joints.h"
#include "pipeline/pipeline_config.h"

namespace orpose::temporal {

bool SamplingSweepOptions::Check(std::string* why) const {
  for (double s : steps) {
    if (!(s > 0)) {
      *why = "steps: every step size must be positive";
      return false;
    }
  }
  return true;
}

bool GridSearchOptions::Check(std::string* why) const {
  for (double g : gamma) {
    if (!(g > 1)) return *why = "gamma: every value must exceed 1 (eq. 4.4)", false;
  }
  for (double a : alpha) {
    if (!(a > 0)) return *why = "alpha: every value must be positive", false;
  }
  if (!lambda.empty() && (alpha.empty() || beta.empty() || gamma.empty())) {
    return *why = "alpha, beta and gamma need at least one value each (or lambda: [] to skip the search)", false;
  }
  return true;
}

bool NoisyInitOptions::Check(std::string* why) const {
  if (JointIndex(part) < 0) {
    *why = "part: '" + part + "' is not an MVOR joint name (head, neck, left_shoulder, ..., right_wrist)";
    return false;
  }
  return true;
}

void TemporalExperimentOptions::Describe(OptionsDescriber& d) {
  d.Field("pipeline", &pipeline, "pipeline config with the per-view candidates stage (run once per sequence)")
      .Path();
  d.Field("dataset", &dataset, "the synthetic dataset folder (orpose synth --out)").Path();
  d.Field("sequences", &sequences, "recording folders under `dataset`: S1, S2, ... in this order");
  d.Field("annotations", &annotations, "MVOR-style ground truth; empty = <dataset>/annotations.json").Path();
  d.Field("out", &out, "results folder (tables, plots, results.json)").Path();
  d.Field("detectors", &detectors,
          "part detectors to run the experiments with: pose3dps (our 3DPS candidates) and/or oracle "
          "(the BPD stand-in of stages/temporal/oracle_detector.h)")
      .OneOf({"pose3dps", "oracle"});
  d.Field("candidates_stage", &candidates_stage, "the pipeline's instance with per-view skeleton candidates");
  d.Field("threads", &threads, "pipeline and tracker worker threads (0 = all cores); results do not depend on it")
      .Min(0);
  d.Field("compare_gamma", &compare_gamma,
          "Fig. 4.5 also with this gamma (eq. 4.4; 0 = not): at the thesis's 1.01 a blob with Conf 1 barely attracts")
      .Min(0);
  d.Field("misdetection_distance_m", &misdetection_distance_m,
          "a ground-truth part counts as detected when a blob of it is this close (Table 4.1)")
      .Range(0.01, 2);
  d.Group("blobs", &blobs, "detector pose3dps: how candidates become blobs (stages/temporal/blobs.h)");
  d.Group("oracle", &oracle, "detector oracle: the BPD stand-in (stages/temporal/oracle_detector.h)");
  d.Field("theta_m", &theta_m, "trajectory sphere radius theta (§4.2.1, thesis 0.4)").Range(0.01, 5);
  d.Group("energy", &energy, "the MRF's weights (eq. 4.1-4.4, §4.3.1)");
  d.Group("schedule", &schedule, "the coarse-to-fine label schedule (§4.2.3.4, §4.3.1)");
  d.Group("trws", &trws, "the TRW-S solver (stages/temporal/trws.h)");
  d.Group("sampling_sweep", &sampling_sweep, "Fig. 4.4: dense vs sparse sampling against the initial step");
  d.Group("robust_error", &robust_error, "Fig. 4.6: per-part error with and without the robust error");
  d.Group("noisy_init", &noisy_init, "Table 4.2: noisy initialisation");
  d.Group("grid_search", &grid_search, "§4.3.1: the parameter grid search on one sequence");
}

bool TemporalExperimentOptions::Check(std::string* why) const {
  if (pipeline.empty() || dataset.empty() || out.empty()) {
    *why = "pipeline, dataset and out are required";
    return false;
  }
  if (sequences.empty()) {
    *why = "sequences: name at least one recording folder";
    return false;
  }
  const int n = static_cast<int>(sequences.size());
  if (sampling_sweep.sequence > n || robust_error.sequence > n || grid_search.sequence > n) {
    *why = "sampling_sweep.sequence / robust_error.sequence / grid_search.sequence: only " + std::to_string(n) + " sequences are listed";
    return false;
  }
  for (int s : noisy_init.sequences) {
    if (s < 1 || s > n) {
      *why = "noisy_init.sequences: " + std::to_string(s) + " is not in 1.." + std::to_string(n);
      return false;
    }
  }
  if (compare_gamma != 0 && compare_gamma <= 1) {
    *why = "compare_gamma: must exceed 1 (eq. 4.4), or be 0 to skip the comparison";
    return false;
  }
  return Tracker().Check(why);
}

TrackerOptions TemporalExperimentOptions::Tracker() const {
  TrackerOptions t;
  t.theta_m = theta_m;
  t.energy = energy;
  t.robust_error = energy.robust_error;  // TrackerOptions copies its flag into the energy
  t.schedule = schedule;
  t.trws = trws;
  t.trws.record_history = false;
  return t;
}

Status LoadTemporalExperimentOptions(const std::string& path, const std::vector<std::string>& overrides,
                                     TemporalExperimentOptions* out) {
  ConfigNode root;
  ORPOSE_RETURN_IF_ERROR(LoadConfigFile(path, &root));
  for (const std::string& o : overrides) ORPOSE_RETURN_IF_ERROR(ApplyOverride(o, &root));
  TemporalExperimentOptions o;
  o.trws.max_iterations = 30;  // per label iteration; the schedule runs ~12 of them (§4.3.1)
  ORPOSE_RETURN_IF_ERROR(ReadOptions(root, "", &o));
  if (o.annotations.empty()) o.annotations = (std::filesystem::path(o.dataset) / "annotations.json").string();
  *out = std::move(o);
  return Status::Ok();
}

}  // namespace orpose::temporal
