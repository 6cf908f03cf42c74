// `orpose train calibration CONFIG`: what mv_refine's energy (§6.2.4.2,
// eq. 6.2-6.5) needs from training data:
//   - Platt parameters (platt.h) that turn the part templates' scores into
//     the probabilities conf of Φconf (eq. 6.3): the thesis reads conf from
//     a sigmoid ConvNet (§6.2.2), our templates give unbounded scores;
//   - the mean part lengths μij of Ψ (eq. 6.5), "computed over the entire
//     training dataset" (part_lengths.h).
//
// Per recording (train and held-out), `pipeline` is opened with
// `recording=<dataset>/<name>` and run up to `scores_stage` and
// `depth_stage` (cached shards are reused; stages/fusion/candidates_source.h),
// and every view-frame with MVOR-style 2D ground truth is sampled:
//
//   level     per annotated person, the pyramid level training took its
//             positive from (stages/train/training_data.h): the person's
//             depth Z = median of the filtered depth at its labelled joints,
//             target scale s = model_height_px Z / (fy reference_height_m),
//             then the level of `s` in log scale (confidence.h NearestLevel,
//             the rule mv_refine's step 3 applies to a detection's scale).
//             A person with fewer than 2 joints on valid depth has no level.
//   positive  per visible joint (v = 2) of that person: the max over the
//             joint's mixtures (as mv_refine reads them, confidence.h: the
//             appearance term without the mixture biases, score_maps.h) of
//             its score map at the joint's cell of the
//             level (cell of pixel x: round((x + 0.5) s / cell_size - 0.5),
//             feature_pyramid.h). With level_window = 1 the max also runs over
//             the levels just above and below (optimistic: the negatives stay
//             at the matched level). Default 0: exactly the level mv_refine
//             reads for a person of that size.
//   negative  per view-frame and matched level: up to negatives_per_frame
//             cells (split over the frame's matched levels), drawn without
//             replacement by a generator seeded from `seed`, the recording,
//             the view and the group (the same samples whatever the order or
//             thread count), among the cells farther than margin_cells
//             (Chebyshev, in cells) from every labelled joint of every person
//             of the image and outside every box-only annotation (an unposed
//             person is not background); each such cell gives one negative
//             per joint (that joint's max over mixtures). A view-frame
//             without a posed person (an empty room) has no level and gives
//             no samples.
//   skipped   cells part scoring did not evaluate (-inf: the depth-guided
//             pyramid's eval mask, stages/part_scoring/eval_mask.h; NaN):
//             mv_refine gives them probability 0 whatever the fit
//             (confidence.cc), so they are neither positives nor negatives
//             (counted).
//
// Fit: per joint with at least min_joint_positives positives, FitPlatt over
// that joint's samples; the global pair over all joints' samples (the
// fallback of joints with fewer). `class_prior`: the sampled ratio of
// positives to negatives (a few joints among many cells per frame, set by
// negatives_per_frame) is in B; `balanced` removes it (B += log(N+/N-), per
// fit), so P = 0.5 where a score is equally likely under the joint and the
// background: a likelihood ratio that does not depend on how many
// negatives were drawn; `sampled` keeps Platt's B as fitted.
//
// Part lengths (eq. 6.5): the annotations3D of the training recordings'
// multi-view frames (MultiviewFrameId), joints with v > 0, through
// part_lengths.h MedianPartLengths (or MeanPartLengths with `lengths: mean`):
// the median by default, because a few mislabelled or side-swapped 3D
// joints (MVOR has them; 5 unlabelled heads at the origin) pull a mean by
// their whole error while the median of ~hundreds of samples per edge does
// not move; on clean data the two agree to millimetres.
//
// Outputs, each written atomically (io/atomic_file.h):
//   <platt>                 "orpose.platt" v1 (platt.h), per-joint overrides
//   <lengths>               "orpose.part_lengths" v1 (part_lengths.h)
//   <report>.json / .md     counts, the fits (A, B, NLL, iterations, AUC),
//                           and on the held-out recordings (when named) the
//                           NLL, AUC and a reliability table: predicted
//                           probability bins against observed frequency,
//                           with the parameters as fitted (sampled prior:
//                           the held-out set is sampled the same way), and
//                           the class-balanced check (each class weighted
//                           1 / its count) for the balanced parameters.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/joints.h"
#include "io/mvor_annotations.h"
#include "io/recording.h"
#include "io/options.h"
#include "io/status.h"
#include "pipeline/registry.h"
#include "stages/mv_refine/part_lengths.h"
#include "stages/mv_refine/platt.h"

namespace orpose::mvrefine {

struct TrainCalibrationOptions {
  std::string pipeline;                 // pipeline config with the part scoring and depth stages
  std::string dataset;                  // folder of the recordings (and annotations.json)
  std::vector<std::string> train;       // recording folders under `dataset` to fit on
  std::vector<std::string> heldout;     // recording folders to check the fit on (optional)
  std::string annotations;              // MVOR-style ground truth; default <dataset>/annotations.json
  std::string platt;                    // output: Platt calibration (platt.h)
  std::string lengths;                  // output: mean part lengths (part_lengths.h)
  std::string report;                   // output stem: <report>.json, <report>.md; default <platt> minus .json
  std::string scores_stage = "part_scoring";  // instance writing score maps (stages/pose3dps/score_maps.h)
  std::string depth_stage = "depth_decode";   // instance writing depth.Z (median-filtered metres)
  int threads = 0;                      // pipeline threads (0 = all cores); results do not depend on it
  int mvor_day = 0;                     // day of the MVOR image ids; 0 = from the recording name (day<D>)
  double model_height_px = 200;         // person height in a level the templates match (train_options.h)
  double reference_height_m = 1.7;      // the metric height standing for a person (train_options.h)
  int level_window = 0;                 // positives: max over matched level +- this (0 or 1)
  int margin_cells = 3;                 // negatives: farther than this (cells) from every labelled joint
  int negatives_per_frame = 100;        // negative cells per view-frame (each gives one sample per joint)
  int seed = 1;                         // negative sampling
  int min_joint_positives = 30;         // a joint gets its own (A, B) with at least this many positives
  std::string class_prior = "balanced"; // balanced | sampled (see the header)
  std::string lengths_estimator = "median";  // median | mean
  int reliability_bins = 10;            // bins of predicted probability in the report

  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;
};

// Reads `path` with `overrides` ("key.path=value"); paths resolve against
// the file that set them; errors carry file:line and the key.
Status LoadTrainCalibrationOptions(const std::string& path, const std::vector<std::string>& overrides,
                                   TrainCalibrationOptions* out);

// Scores and labels per joint (label 1 = positive).
struct CalibrationSamples {
  std::array<std::vector<double>, kNumJoints> scores;
  std::array<std::vector<int>, kNumJoints> labels;
  std::vector<std::string> recordings;
  int view_frames = 0;          // view-frames with ground truth that were sampled
  int persons = 0;              // annotated persons with a matched level
  int persons_without_level = 0;  // fewer than 2 labelled joints on valid depth
  int positives_not_evaluated = 0;  // visible joints on a -inf / NaN cell or outside the level
  int negatives_not_evaluated = 0;  // sampled cells skipped for the same reason (never drawn)
  std::array<int, kNumJoints> positives{}, negatives{};
  void Append(const CalibrationSamples& other);
};

// Runs `pipeline` over `recording_dir` up to the score and depth stages and
// samples its annotated view-frames (appends to `out`).
Status CollectCalibrationSamples(const TrainCalibrationOptions& o, const StageRegistry& registry,
                                 const MvorAnnotations& annotations, const std::string& recording_dir,
                                 CalibrationSamples* out);

// Appends the 3D poses of the recording's multi-view frames (annotations3D,
// joints with v > 0; NaN = unlabelled; MVOR's camera-1 frame, which lengths
// do not depend on).
Status CollectPoses3D(const MvorAnnotations& annotations, const Recording& recording, int mvor_day,
                      std::vector<fusion::Joints3>* poses);

// Area under the ROC curve of `scores` for `labels` (ties count half);
// NaN without both classes.
double RocAuc(const std::vector<double>& scores, const std::vector<int>& labels);

struct TrainCalibrationReport {
  std::string platt, lengths, report_json, report_md;
  PlattCalibration calibration;
  PartLengths part_lengths;
  double train_auc = 0, heldout_auc = 0;  // of the calibrated probabilities, all joints pooled (NaN: none)
};

Status TrainCalibration(const TrainCalibrationOptions& o, const StageRegistry& registry,
                        TrainCalibrationReport* report);

}  // namespace orpose::mvrefine
