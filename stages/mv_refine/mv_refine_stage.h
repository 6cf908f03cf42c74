// mv_refine: multi-view RGB-D energy refinement of the fused skeletons
// (MISSION.md stage 7, §6.2.4.2, eq. 6.2-6.5; energy.h, refine.h).
//
// Per multi-view frame of a shard (ShardScope::kAllViews; inputs fusion,
// part_scoring, depth_decode — renamed with the *_input options):
//   1. fusion's `frame_<group %06d>.json` (stages/fusion/skeletons_json.h);
//   2. per view of the shard that has a frame in the group: depth_decode's
//      `frame_<group>.exr` (depth.Z, median-filtered, metres) and, when
//      Φconf is on, part_scoring's score maps (stages/pose3dps/score_maps.h);
//   3. per skeleton and view, the pyramid level whose scale matches the
//      person: the supporting candidate's `scale` in a view that detected
//      it, else that scale carried over by the neck's depth and the focal
//      lengths (a person's image size goes as f / z, so the matching level
//      scale goes as z / f); conf = DT(Platt(max over mixtures)) on that
//      level (confidence.h);
//   4. RefineSkeleton (head and neck fixed, (n, s) schedule, optional
//      Ceres polish) -> `<output>/frame_<group %06d>.json`: the fusion
//      format with the refined joints, "fused_room_keypoints" (the input),
//      and "energy" (λ1, λ2, E before/after, per round, polish outcome, and
//      per joint Φconf, Φdepth, Ψ to the parent, views counted, movement).
//
// Missing data: a view without a frame in the group, without depth, or
// without score maps drops out of the sums it would feed (counted:
// "views_missing", "views_without_depth", "views_without_scores"); a frame
// is still refined from the others. A frame fusion did not write is an item
// error. Φconf needs Platt parameters (platt.h) from `platt_file`: with
// lambda_conf > 0 and no file the options are rejected, unless
// `without_platt: no_conf` runs with λ1 = 0 (and reads no score maps).
//
// Skeletons of a frame are refined on ctx.threads() threads; each is
// independent, so the output does not depend on the thread count.
//
// Summary: items_ok (frames written); counts "skeletons", "views_*",
// "polish_accepted"; timings_s "read", "maps", "round_<k>" and "polish"
// (summed over skeletons: CPU time), "write".
#pragma once

#include <string>
#include <vector>

#include "pipeline/stage.h"

namespace orpose {

struct MvRefineOptions {
  double lambda_conf = 2;           // λ1 (§6.3.3)
  double lambda_depth = 0.5;        // λ2 (§6.3.3)
  std::vector<int> label_counts = {3, 5, 7, 7};                  // n per round
  std::vector<double> label_steps_m = {0.50, 0.10, 0.02, 0.01};  // s per round, metres
  std::vector<std::string> fixed_joints = {"head", "neck"};      // not moved (§6.3.3)
  double depth_truncation_m = 0.5;  // cap of one view's |D - Z| (energy.h)
  double depth_offset_m = 0;        // expected depth of a joint centre behind the seen surface (energy.h)
  double lambda_length = 1;         // weight of Ψ (eq. 6.2: 1)
  double distance_unit_m = 1;       // unit of the distances in Φdepth and Ψ (the thesis does not say)
  double dt_quad = 0.05;            // distance transform: confidence lost per squared cell (not in the thesis)
  std::string platt_file;           // Platt calibration of the part scores (platt.h); content in the key
  std::string without_platt = "fail";  // fail | no_conf: what lambda_conf > 0 without platt_file does
  std::string lengths_file;         // mean part lengths (part_lengths.h); "" = built-in MVOR means
  bool polish = false;              // continuous Ceres polish after the discrete rounds
  int polish_iterations = 100;
  double polish_soft_abs_m = 0.005; // ε of the polish's smooth |.|
  std::string fusion_input = "fusion";
  std::string scores_input = "part_scoring";
  std::string depth_input = "depth_decode";

  void Describe(OptionsDescriber& d) {
    d.Field("lambda_conf", &lambda_conf, "λ1: weight of Φconf, eq. 6.2 (thesis: 2)").Range(0, 1e6);
    d.Field("lambda_depth", &lambda_depth, "λ2: weight of Φdepth, eq. 6.2 (thesis: 0.5)").Range(0, 1e6);
    d.Field("label_counts", &label_counts, "labels per axis n of each coarse-to-fine round, odd (thesis: 3 5 7 7)");
    d.Field("label_steps_m", &label_steps_m, "label step s of each round, metres (thesis: 0.5 0.1 0.02 0.01)");
    d.Field("fixed_joints", &fixed_joints, "joints the refinement does not move (thesis: head, neck)");
    d.Field("depth_truncation_m", &depth_truncation_m,
            "cap of one view's |D - Z| in Φdepth, and the cost of a pixel without depth, metres").Range(1e-3, 100);
    d.Field("depth_offset_m", &depth_offset_m,
            "Φdepth: expected depth of a joint centre behind the surface a camera sees, metres (thesis: 0, its "
            "ground truth lies on the depth surface)").Range(0, 1);
    d.Field("lambda_length", &lambda_length, "weight of the part-length term Ψ (eq. 6.2: 1)").Range(0, 1e6);
    d.Field("distance_unit_m", &distance_unit_m,
            "unit in which Φdepth and Ψ measure distances, metres (1 = metres, 0.01 = centimetres)").Range(1e-4, 10);
    d.Field("dt_quad", &dt_quad,
            "distance transform of the confidence maps: confidence lost per squared cell (0 = none)").Range(0, 1e3);
    d.Field("platt_file", &platt_file, "Platt calibration of the part scores (JSON, stages/mv_refine/platt.h)");
    d.Field("without_platt", &without_platt,
            "lambda_conf > 0 without platt_file: fail (reject the options) or no_conf (run with lambda_conf = 0)")
        .OneOf({"fail", "no_conf"});
    d.Field("lengths_file", &lengths_file, "mean part lengths (JSON, part_lengths.h); empty = built-in MVOR means");
    d.Field("polish", &polish, "polish the discrete result with a continuous Ceres (L-BFGS) minimisation");
    d.Field("polish_iterations", &polish_iterations, "polish iterations at most").Range(1, 10000);
    d.Field("polish_soft_abs_m", &polish_soft_abs_m, "polish: epsilon of sqrt(x^2 + eps^2) - eps for |x|, metres")
        .Range(1e-6, 1);
    d.Field("fusion_input", &fusion_input, "name of the fusion instance to read").NotInKey();
    d.Field("scores_input", &scores_input, "name of the part_scoring instance to read").NotInKey();
    d.Field("depth_input", &depth_input, "name of the depth_decode instance to read").NotInKey();
  }
  bool Check(std::string* why) const;
  bool UsesConf() const { return lambda_conf > 0 && !platt_file.empty(); }
};

class MvRefineStage : public StageWithOptions<MvRefineOptions> {
 public:
  const char* type() const override { return "mv_refine"; }
  int version() const override { return 1; }
  ShardScope scope() const override { return ShardScope::kAllViews; }
  std::vector<std::string> default_inputs() const override { return {"fusion", "part_scoring", "depth_decode"}; }
  std::vector<std::string> KeyFiles() const override;
  ShardSummary Run(StageContext& ctx, const ShardId& shard) override;
};

// "frame_000012.json"
std::string MvRefineFileName(int group);

}  // namespace orpose
