#include "stages/register_stages.h"

#include "stages/depth_decode/depth_decode.h"
#include "stages/eval/eval_commands.h"
#include "stages/experiments/fig_5_1_command.h"
#include "stages/experiments/multiview_command.h"
#include "stages/features/features_stage.h"
#include "stages/fusion/fusion_stage.h"
#include "stages/mv_refine/mv_refine_stage.h"
#include "stages/sweep/sweep_command.h"
#include "stages/part_scoring/part_scoring_stage.h"
#include "stages/pose3dps/pose3dps_stage.h"
#include "stages/rf_prior/rf_prior_stage.h"
#include "stages/temporal/experiment_command.h"
#include "stages/temporal/temporal_stage.h"
#include "stages/train/train_command.h"

namespace orpose {

void RegisterStages(StageRegistry* registry) {
  registry->Register<DepthDecodeStage>(
      "16-bit depth to metric float depth: invalid kept invalid, 7x7 median, back-projection (§6.2.4.2)");
  registry->Register<FeaturesStage>(
      "feature pyramid per view-frame: FMP HOG on colour (ihog) and depth (dhog), HONV, HDD (§5.2.2-5.3.2)");
  registry->Register<PartScoringStage>(
      "the model's part templates over each feature pyramid level -> score maps per joint and mixture (eq. 5.2)");
  registry->Register<Pose3dpsStage>(
      "3D pictorial structures: exact tree DP with psi2D / psi3D pairwise terms, Alg. 5.1, NMS (§5.2.4-5.2.5)");
  registry->Register<FusionStage>(
      "multi-view fusion: merge cross-view skeletons with head and neck within T_s, shoulder L/R association, side votes (§6.2.4.1)");
  registry->Register<MvRefineStage>(
      "multi-view RGB-D energy refinement: Φconf + Φdepth + part lengths, coarse-to-fine labels, exact tree DP (§6.2.4.2)");
  registry->Register<TemporalStage>(
      "temporal tracking over the whole sequence: blobs, root trajectories, greedy part init, MRF of eq. 4.1 "
      "(kinematic + temporal terms), coarse-to-fine TRW-S (§4.2)");
  registry->Register<RfPriorStage>(
      "RF prior: P(valid) of each 3D skeleton candidate from auto-context random forests; flags the "
      "spurious ones, keeping them in the output (§6.2.3)");
}

void AddStageCommands(CommandTable* table) {
  eval::AddEvalCommands(table);
  train::AddTrainCommands(table);
  sweep::AddSweepCommands(table);
  temporal::AddExperimentCommands(table, {experiments::Fig51Command(), experiments::MultiviewCommand()});
}

}  // namespace orpose
