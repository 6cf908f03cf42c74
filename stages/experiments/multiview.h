// `orpose experiment multiview CONFIG`: the multi-view experiments of thesis
// §6.3 (Table 6.2, Fig. 6.6a, Fig. 6.6b) by k-fold cross-validation over the
// recordings of a dataset, composed from the stages and trainers that exist:
//
// Per fold (the recordings split into `folds` contiguous groups; fold k holds
// group k out and trains on the others):
//   1. `<out>/fold<k>/base.yaml`: the pipeline (`pipeline`, the per-view
//      chain and fusion, §6.2.4.1) with `select.frames` = `frames`, so every
//      recording is subsampled the same way in training and evaluation;
//   2. the RF prior (§6.2.3) fitted on the training recordings' candidates
//      and evaluated on the held-out one: `orpose train prior`'s trainer
//      (stages/rf_prior/train_prior.h) with the config `prior` and its
//      pipeline, dataset, train, heldout and model set for the fold ->
//      `<out>/fold<k>/prior.yaml` (+ .eval.json, .eval.png: the fold's
//      Fig. 6.6a);
//   3. mv_refine's calibration (§6.2.4.2: Platt parameters for Φconf, part
//      lengths μij for Ψ) by `orpose train calibration`'s trainer
//      (stages/mv_refine/train_calibration.h) with the config `calibration`
//      -> `<out>/fold<k>/platt.json`, `part-lengths.json`;
//   4. the held-out recording through the pipeline with added instances
//      (--set overrides, stages/fusion/candidates_source.h):
//        (a) `fusion_stage` of the base pipeline: all candidates, no prior;
//        (b) `rf_prior` (the fold's model) and `fusion_stage` re-wired to
//            fuse the prior-kept candidates (fusion's reader skips
//            "prior_rejected");
//        (c) `mv_refine` on (b) with λ1 = lambda_conf, λ2 = lambda_depth
//            (thesis §6.3.3: 2 and 0.5);
//        (d) `mv_refine_nodepth`: (c) with λ2 = 0 (without Φdepth).
//
// Evaluation (stages/eval/eval3d.h), pooled over the held-out folds against
// the ground truth of the evaluated multi-view frames only:
//   Table 6.2   3D joint error (cm, mean ± std) per joint row by supporting
//               views (1, 2, 3, ..., all) for (b) initial, (c) refined and
//               (d) without Φdepth;
//   Fig. 6.6b   3D detection precision-recall (head and neck < 30 cm) of (a)
//               without and (b) with the prior, AP of (a)-(d);
//   Fig. 6.6a   the folds' held-out prior accuracy per auto-context layer,
//               with and without flipping, and their mean.
// Outputs under `out`: multiview.{md,csv,json}, fig-6-6a.png, fig-6-6b.png,
// the per-fold folders; with `results`, the .md and the .png are copied
// there (the small files a repository keeps).
#pragma once

#include <string>
#include <vector>

#include "io/options.h"
#include "io/status.h"
#include "pipeline/registry.h"

namespace orpose::experiments {

struct MultiviewExperimentOptions {
  std::string pipeline;                 // pipeline config: per-view chain + fusion (configs/experiments/mv-ct.yaml)
  std::string dataset;                  // folder of the recordings (and annotations.json)
  std::string annotations;              // MVOR-style ground truth; default <dataset>/annotations.json
  std::vector<std::string> recordings;  // recording folders under `dataset`, in fold order
  int folds = 0;                        // cross-validation folds; 0 = one per recording
  std::vector<int> frames;              // [begin, end) of frame groups per recording; [] = all
  std::string prior;                    // `orpose train prior` config (configs/prior/*.yaml)
  std::string calibration;              // `orpose train calibration` config (configs/calibration/*.yaml)
  std::string candidates_stage = "pose3dps";  // the per-view candidates instance
  std::string fusion_stage = "fusion";        // the fusion instance
  std::string scores_stage = "part_scoring";  // mv_refine's score maps
  std::string depth_stage = "depth_decode";   // mv_refine's depth
  double prior_threshold = -1;          // rf_prior's threshold for (b); negative = the model's own
  double lambda_conf = 2;               // λ1 (§6.3.3)
  double lambda_depth = 0.5;            // λ2 (§6.3.3); variant (d) sets it to 0
  int mvor_day = 0;                     // day of the MVOR frame ids; 0 = from the recording name
  double hit_distance = 0.30;           // 3D detection: head and neck both below it, metres (§6.3.3)
  int threads = 0;                      // pipeline threads (0 = all cores); results do not depend on it
  std::string out;                      // output folder
  std::string results;                  // optional: copy of the .md and .png (e.g. results/multiview-mv-ct)

  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;
};

// Reads `path` with `overrides` ("key.path=value"); paths resolve against
// the file that set them; errors carry file:line and the key. A recording
// folder that does not exist is an error naming the file and `recordings`.
Status LoadMultiviewExperimentOptions(const std::string& path, const std::vector<std::string>& overrides,
                                      MultiviewExperimentOptions* out);

// The held-out recordings of each fold (contiguous groups, in order).
std::vector<std::vector<std::string>> FoldRecordings(const MultiviewExperimentOptions& o);

Status RunMultiviewExperiment(const MultiviewExperimentOptions& o, const StageRegistry& registry);

}  // namespace orpose::experiments
