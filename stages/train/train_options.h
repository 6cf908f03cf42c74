// `orpose train parts CONFIG`: the options of one training run, read
// strictly from YAML (every key documented; --set overrides as everywhere).
//
//   name: sv-ct-ihog-hdd-psi3d4
//   output: ../../models/sv-ct-ihog-hdd-psi3d4.json   # relative to this file
//   dataset: {root: ../../workspace/synth-sv-ct, recordings: [day1, ..., day6]}
//   features: {descriptors: [ihog, hdd], levels_per_octave: 5}
//   model: {pairwise: psi3d_4, mixtures: 6}
//   schedule: {joint_rounds: 2, latent_rounds: 2}
//   evaluation: {recordings: [day7]}
#pragma once

#include <string>
#include <vector>

#include "io/options.h"
#include "stages/features/feature_set.h"

namespace orpose::train {

struct DatasetOptions {
  std::string root;                       // folder of the annotations' file names
  std::string annotations = "annotations.json";  // MVOR-style JSON, relative to root
  std::vector<std::string> recordings;    // recordings (first folder of file_name) to train on; empty = all
  int max_positive_frames = 0;            // 0 = every frame with an annotated pose
  int max_negative_frames = 0;            // 0 = every frame without any annotation
  int min_joints = 10;                    // a positive needs this many labelled joints (FMP: all)
  bool flip = true;                       // left/right flip augmentation (§5.2.5, FMP)
  void Describe(OptionsDescriber& d);
};

struct ModelShapeOptions {
  std::string pairwise = "psi3d_4";       // psi2d | psi3d_1 .. psi3d_4 (eq. 5.4-5.7)
  int mixtures = 6;                       // K per joint (§5.2.5, FMP: 6)
  int filter_cells = 5;                   // template side in cells (FMP: 5 x 5)
  double model_height_px = 200;           // a person's height in the level a positive is taken from
  double reference_height_m = 1.7;        // the metric height that stands for a person
  std::string cluster_space = "2d";       // mixtures by k-means of child-parent offsets in 2d (§5.3.2) or 3d
  double max_dist_3d_m = 0.9;             // Alg. 5.1's maxDist3D
  void Describe(OptionsDescriber& d);
};

struct ScheduleOptions {
  int part_negatives = 300;        // stage 1: random negative windows per part
  int joint_rounds = 3;            // stage 2: mine + QP rounds with fixed mixtures
  int latent_rounds = 2;           // stage 3: relabel + mine + QP rounds
  int mine_negative_frames = 60;   // frames without people mined per round
  int mine_positive_frames = 30;   // frames with people mined per round (regions away from them)
  int negatives_per_frame = 100;   // hard negatives kept per frame, best first
  double mining_nms = 0.8;         // NMS overlap while mining (1 = none; see trainer.h)
  double mining_threshold = -1e9;  // candidates scoring below it are not mined (FMP: -1; see trainer.h)
  double away_overlap = 0.1;       // a candidate in a frame with people is a negative when it covers
                                   // less than this fraction of every person box
  double C = 0.002;                // SVM cost per example (FMP: 0.002)
  double gap_tolerance = 0.01;     // QP stop: relative duality gap
  int max_qp_passes = 60;
  int cache_mb = 4000;             // negative cache cap; easy negatives are dropped beyond it
  void Describe(OptionsDescriber& d);
};

struct HeldOutOptions {
  std::vector<std::string> recordings;  // evaluated after training (none = no evaluation)
  int max_frames = 0;                   // 0 = every frame of those recordings
  double threshold = -1.0;              // detection threshold for the held-out results
  void Describe(OptionsDescriber& d);
};

struct TrainPartsOptions {
  std::string name;
  std::string output;   // the model JSON (held-out scores beside it: <output minus .json>.eval.json)
  std::string workdir;  // resumable state; default <output>.work
  DatasetOptions dataset;
  features::FeatureOptions features;
  ModelShapeOptions model;
  ScheduleOptions schedule;
  HeldOutOptions evaluation;
  int seed = 1;
  int threads = 1;
  int stop_after_step = 0;  // 0 = train to the end; N = stop after step N (resume later)
  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;             // what any use of the options needs
  bool CheckForTraining(std::string* why) const;  // and training: the full pyramid (evaluation may guide it)
};

// Loads CONFIG (+ overrides "a.b=v") strictly; relative paths (output,
// workdir, dataset.root) resolve against the file that set them.
Status LoadTrainPartsOptions(const std::string& path, const std::vector<std::string>& overrides,
                             TrainPartsOptions* out);

}  // namespace orpose::train
