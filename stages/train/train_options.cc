#include "stages/train/train_options.h"

#include <filesystem>

#include "io/config_node.h"
#include "pipeline/pipeline_config.h"
#include "stages/pose3dps/pairwise.h"

namespace orpose::train {
namespace fs = std::filesystem;

void DatasetOptions::Describe(OptionsDescriber& d) {
  d.Field("root", &root, "folder the annotations' file names are relative to (holds the recordings)");
  d.Field("annotations", &annotations, "MVOR-style ground truth JSON, relative to root");
  d.Field("recordings", &recordings, "recordings (first folder of file_name, e.g. day1) to train on; empty = all");
  d.Field("max_positive_frames", &max_positive_frames, "at most this many frames with people (0 = all)").Min(0);
  d.Field("max_negative_frames", &max_negative_frames, "at most this many frames without people (0 = all)").Min(0);
  d.Field("min_joints", &min_joints, "labelled joints a positive needs (FMP: all 10)").Range(2, 10);
  d.Field("flip", &flip, "add left/right flipped positives (FMP)");
}

void ModelShapeOptions::Describe(OptionsDescriber& d) {
  d.Field("pairwise", &pairwise, "pairwise type (eq. 5.4-5.7)").OneOf({"psi2d", "psi3d_1", "psi3d_2", "psi3d_3", "psi3d_4"});
  d.Field("mixtures", &mixtures, "mixtures per joint (FMP: 6)").Range(1, 32);
  d.Field("filter_cells", &filter_cells, "template side in cells (FMP: 5)").Range(1, 15);
  d.Field("model_height_px", &model_height_px, "person height, level pixels, at which positives are taken").Min(20);
  d.Field("reference_height_m", &reference_height_m, "metric height standing for a person (metres)").Range(0.5, 3);
  d.Field("cluster_space", &cluster_space, "mixtures by k-means of child-parent offsets in 2d (§5.3.2) or 3d")
      .OneOf({"2d", "3d"});
  d.Field("max_dist_3d_m", &max_dist_3d_m, "maxDist3D of Alg. 5.1 (metres)").Range(0.05, 5);
}

void ScheduleOptions::Describe(OptionsDescriber& d) {
  d.Field("part_negatives", &part_negatives, "stage 1: random negative windows per part").Min(1);
  d.Field("joint_rounds", &joint_rounds, "stage 2 rounds (mine + QP) with fixed mixtures").Min(0);
  d.Field("latent_rounds", &latent_rounds, "stage 3 rounds (relabel mixtures + mine + QP)").Min(0);
  d.Field("mine_negative_frames", &mine_negative_frames, "frames without people mined per round").Min(0);
  d.Field("mine_positive_frames", &mine_positive_frames, "frames with people mined per round (away from them)").Min(0);
  d.Field("negatives_per_frame", &negatives_per_frame, "hard negatives kept per mined frame, best first").Min(1);
  d.Field("mining_nms", &mining_nms, "NMS overlap while mining (1 = none: every root location above the threshold)")
      .Range(0, 1);
  d.Field("mining_threshold", &mining_threshold,
          "candidates below this score are not mined (FMP: -1; default: the best of every frame are kept)");
  d.Field("away_overlap", &away_overlap, "largest fraction of a person box a negative may cover").Range(0, 1);
  d.Field("C", &C, "SVM cost per example (FMP: 0.002)").Min(0);
  d.Field("gap_tolerance", &gap_tolerance, "QP stops at this relative duality gap").Range(0, 1);
  d.Field("max_qp_passes", &max_qp_passes, "QP passes at most per solve").Min(1);
  d.Field("cache_mb", &cache_mb, "memory cap of the negative cache (MB)").Min(16);
}

void HeldOutOptions::Describe(OptionsDescriber& d) {
  d.Field("recordings", &recordings, "recordings evaluated after training (PCK, AP); empty = none");
  d.Field("max_frames", &max_frames, "at most this many held-out frames (0 = all)").Min(0);
  d.Field("threshold", &threshold, "detection threshold for the held-out results");
}

void TrainPartsOptions::Describe(OptionsDescriber& d) {
  d.Field("name", &name, "model name (free text)");
  d.Field("output", &output, "model JSON to write (relative to the config file)");
  d.Field("workdir", &workdir, "resumable training state (default <output>.work)").NotInKey();
  d.Group("dataset", &dataset, "training data");
  d.Group("features", &features, "the descriptor set and pyramid (stages/features)");
  d.Group("model", &model, "model shape");
  d.Group("schedule", &schedule, "the structured SVM's staged schedule");
  d.Group("evaluation", &evaluation, "held-out evaluation after training");
  d.Field("seed", &seed, "seed of every random choice").Min(0);
  d.Field("threads", &threads, "worker threads (results do not depend on them)").Min(1).NotInKey();
  d.Field("stop_after_step", &stop_after_step, "stop after this step (0 = train to the end); a rerun resumes")
      .Min(0)
      .NotInKey();
}

bool TrainPartsOptions::Check(std::string* why) const {
  if (output.empty()) {
    *why = "output: a model file to write is required";
    return false;
  }
  if (dataset.root.empty()) {
    *why = "dataset.root: the dataset folder is required";
    return false;
  }
  if (features.filter_cells != model.filter_cells) {
    *why = "features.filter_cells (" + std::to_string(features.filter_cells) + ") must equal model.filter_cells (" +
           std::to_string(model.filter_cells) + "): the padding is made for the templates";
    return false;
  }
  return true;
}

bool TrainPartsOptions::CheckForTraining(std::string* why) const {
  if (!Check(why)) return false;
  if (features.pyramid != "full") {
    *why = "features.pyramid: training needs the full pyramid (positives are taken at their person's level); "
           "a depth-guided pyramid is for evaluation (--eval-only)";
    return false;
  }
  return true;
}

Status LoadTrainPartsOptions(const std::string& path, const std::vector<std::string>& overrides,
                             TrainPartsOptions* out) {
  ConfigNode root;
  ORPOSE_RETURN_IF_ERROR(LoadConfigFile(path, &root));
  for (const std::string& o : overrides) ORPOSE_RETURN_IF_ERROR(ApplyOverride(o, &root));
  TrainPartsOptions o;
  o.features.levels_per_octave = 5;  // FMP trains with model.interval = 5 (10 at test time)
  ORPOSE_RETURN_IF_ERROR(ReadOptions(root, "", &o));
  o.output = ResolveConfigPath(root, "output", o.output, path);
  o.dataset.root = ResolveConfigPath(root, "dataset.root", o.dataset.root, path);
  o.workdir = o.workdir.empty() ? o.output + ".work" : ResolveConfigPath(root, "workdir", o.workdir, path);
  *out = std::move(o);
  return Status::Ok();
}

}  // namespace orpose::train
