// `orpose experiment fig-5-1`: the situation of the thesis's Fig. 5.1 (§5.2,
// ch. 5) measured on rendered frames. Two people stand one behind the other
// along a camera's viewing direction, so their parts are close in the
// image but apart in depth; a 3DPS model whose pairwise term is psi2D
// (pixel offsets, §5.2.1) may chain the parts of both into one skeleton
// ("a path connecting two nodes lying over two different persons can have a
// weight inferior to a path ... over the same person", Fig. 5.1a), psi3D^4
// (eq. 5.7: the same pixel terms plus | ||X_i - X_j|| - a_ij | in metres,
// Fig. 5.1b) should not.
//
// Frames: the synthetic room and sensor (datasets/, staging.h), one camera
// mounted at `camera_xy`, `camera_height_m` high, aimed along the floor
// direction to `aim_xy`; the front person at `front_distance_m`
// (horizontal, from the camera) facing it, the back person `gap` further
// along the same direction and shifted sideways by `offset` (perpendicular
// to it, positive to the left), for every (gap, offset) of the grid and
// `variants` draws of the people; poses
// are standing poses with seeded per-person variation (ActivityPose kStand /
// kHandsTogether / kReach, seeded by the configuration). The camera is
// mounted low (1.9 m, not the 2.65 m of the ceiling rigs): from a ceiling
// camera a person farther back appears higher in the image, so at gaps of a
// metre and more the two people no longer overlap in 2D and psi2D, too,
// keeps them apart; from 1.9 m the back person's body stays behind the
// front person's head and shoulders at every gap (closest joints of the two
// people 17-20 px apart on average in the default grid).
//
// Model: the hand-built model of the HandBuiltModel test
// (tests/stages/train_end_to_end_test.cc): one mixture, each part's template
// the mean-subtracted ground-truth features of a rendered person
// (ExtractPositives / MakeModelShape, stages/train), the quadratic pixel
// terms `quadratic_weight`, for psi3D^4 also `length_weight` on the 3D term.
// The weight of psi3D^4's 3D term makes a 3D deviation of a limb's
// length (0.3 m) cost what the pixel terms charge for an in-plane deviation
// of 0.3 m at the template's scale (model_height_px 200 for 1.7 m, 6-px
// cells: 0.3 m = 5.9 cells, 0.05 x 5.9^2 = 1.7, i.e. ~6 per metre); the
// HandBuiltModel test's -2 charges a third of that.
// The template person is a third person rendered alone in a separate frame
// (at `template_distance_m`, between the two depths), so the unaries favour
// neither person of the test frames; both models share templates, biases and
// means and differ only in the pairwise term.
//
// Measures, per two-person frame and model (DetectFrame: part scoring, the
// exact tree DP, NMS):
//  - matching: among the best `top_candidates` candidates, each person takes
//    the one whose head and neck lie closest (mean pixel distance) to its
//    own, one to one, greedily by distance, when that distance is below
//    `match_radius` x the person's scale (max side of its labelled-joint box,
//    as PCK's);
//  - mixing (Fig. 5.1a: one skeleton chained through both people): each
//    joint of a candidate matched to person P lies on P when it is
//    PCK-correct for P (thesis protocol below; a joint found where it is but
//    hidden behind the other person shows the other person's pixels), else
//    on the person whose pixel it is placed on in the rendered label buffer
//    (noise-free ground truth of what each pixel shows), else on neither
//    (background); a candidate with joints on both people has as many mixed
//    joints as it has on the person it has fewer on (a wrong-scale skeleton
//    wholly on the other person is a wrong detection, which PCK counts, not
//    a mix). The mixing rate is mixed joints / joints of the matched
//    candidates (10 each);
//  - PCK, thesis protocol (§5.3.3, stages/eval/pck.h: tau = 0.2 max(w, h),
//    detections assigned one to one in score order by joint-box IoU) over
//    the same top candidates, separately for the front and the back person.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/status.h"
#include "stages/pose3dps/detection.h"

namespace orpose::experiments {

struct Fig51Options {
  std::string out = "results/fig-5-1";  // where the table and figures go ("" = write nothing)
  int64_t seed = 51;                    // room, camera jitter, body shapes and poses
  std::vector<double> gaps_m = {0.6, 0.9, 1.2, 1.5};  // back person's extra distance along the viewing direction
  // Its sideways shift (floor, m): at least 0.25 m, so the back person is
  // partly visible beside the front person, not hidden behind it.
  std::vector<double> offsets_m = {-0.45, -0.35, -0.25, 0.25, 0.35, 0.45};
  int variants = 2;  // pose and shape draws per (gap, offset)
  std::array<double, 2> camera_xy{-3.3, 2.8};  // ceiling mount (room frame, metres), a free corner of the room
  double camera_height_m = 1.9;                 // mount height: low, so the back person stays close in the image
  std::array<double, 2> aim_xy{0.3, 1.72};      // floor direction of the people from the camera
  double aim_distance_m = 2.45;                 // the optical axis passes this far along the floor direction ...
  double aim_height_m = 1.2;                    // ... at this height (fixed: the camera does not depend on the grid)
  double front_distance_m = 1.7;                // front person's horizontal distance from the camera
  double template_distance_m = 2.3;             // the template person's
  double clearance_m = 0.3;                     // people keep this far from furniture and walls
  int top_candidates = 5;                       // candidates (best first) matched and scored per frame
  double match_radius = 0.3;                    // head/neck matching radius, fraction of a person's scale
  double quadratic_weight = -0.05;              // dc^2, dr^2 weights of psi2D and psi3D^4 (cells^-2)
  double length_weight = -6.0;                  // psi3D^4's |d3D| weight (metres^-1; see the header)
  int figure_frames = 2;                        // frames drawn: those where psi2D mixes most joints more than psi3D^4

  bool Check(std::string* why) const;
};

// One person's score under one model in one frame.
struct PersonScore {
  bool matched = false;
  int counted = 0;   // joints of the matched candidate (the mixing denominator), 0 when unmatched
  int mixed = 0;     // of which on the person the candidate has fewer joints on (0: not a mix)
  int labelled = 0;  // joints labelled (PCK denominator)
  int correct = 0;   // PCK-correct joints (thesis protocol)
};

struct ModelFrameResult {
  std::array<PersonScore, 2> person;  // 0 front, 1 back
  std::array<int, 2> candidate{-1, -1};  // matched candidate per person (index into `top`), -1 none
  std::vector<SkeletonCandidate> top;    // the best top_candidates candidates
  double seconds = 0;                    // DetectFrame wall time
};

struct Fig51Frame {
  double gap_m = 0, offset_m = 0;  // as configured
  int variant = 0;
  double depth_gap_m = 0;          // measured: back neck's camera depth minus the front neck's
  double min_joint_px = 0;         // closest pair of joints of the two people in the image (pixels)
  std::array<ModelFrameResult, 2> model;  // 0 psi2D, 1 psi3D^4
};

struct Fig51Result {
  std::vector<Fig51Frame> frames;
  double render_s = 0, detect_s = 0;  // wall time
};

inline constexpr std::array<const char*, 2> kFig51Models = {"psi2d", "psi3d_4"};

// Renders every configuration, builds both models, detects and measures.
// When options.out is set, writes fig-5-1.md (table by gap), fig-5-1.csv (per
// frame) and fig-5-1-frame<k>.png (the matched skeletons of both models).
Status RunFig51(const Fig51Options& options, Fig51Result* out);

// The Markdown table by gap (one row per gap and model, plus the total).
std::string Fig51Table(const Fig51Options& options, const Fig51Result& result);

// Mixing rate (mixed / counted joints) of model m over the given frames; NaN when nothing was counted.
double MixingRate(const std::vector<Fig51Frame>& frames, int model);

}  // namespace orpose::experiments
