// The multi-view energy of §6.2.4.2 (eq. 6.2-6.5) for one person:
//
//   E(Δ) = Σ_i [ λ1 Φconf(δ_i) + λ2 Φdepth(δ_i) ] + Σ_(i,j)∈E Ψ_ij(δ_i, δ_j)      (6.2)
//   Φconf(δ_i)  = Σ_v (1 - conf_v,i(proj(P_i, v)))                               (6.3)
//   Φdepth(δ_i) = Σ_v min(|D_v(proj(P_i, v)) - Z(P_i, v) + o|, τ) / u               (6.4)
//   Ψ_ij        = λ_len | ‖P_i - P_j‖ - μ_ij | / u                                (6.5)
//
// with P_i = P_i^0 + δ_i in the room frame, v over the views of the frame.
// Choices the thesis leaves open, and why:
//  - Φconf: the thesis sums conf ∈ [0, 1] and minimises, yet conf is a
//    detection confidence; we sum (1 - conf) so that higher confidence is
//    lower energy (the same minimiser as -conf, non-negative). conf comes
//    from a ConfidenceMap per view and joint (confidence.h); a point behind
//    a camera or off its score map has conf 0.
//  - Φdepth: D is the median-filtered depth (depth_decode, 7x7), read
//    bilinearly where the 4 neighbouring pixels are valid, else the nearest
//    valid of them (no gradient); Z is the point's depth along that camera's
//    optical axis. The thesis's |.| is unbounded: an occluder 2 m in front
//    of a joint would outweigh every other term, so each view's residual is
//    capped at τ (depth_truncation_m; a large τ gives the thesis's term) and
//    a pixel without depth, off the image or behind the camera costs τ.
//  - Views: UseViewsSeeing() restricts each joint to the views its starting
//    point projects into; a view without depth has no Φdepth terms; a view or joint
//    without a ConfidenceMap has no Φconf terms; a view missing from the
//    frame is simply not given. Each drops out of the sums, as the brief asks.
//  - Parameters the thesis does not state, all options, thesis-neutral by
//    default: the unit u of the distances in Φdepth and Ψ (metres; λ1 = 2,
//    λ2 = 0.5 were grid-searched for some unit, and the step sizes are
//    quoted in cm), the weight λ_len of Ψ (1), and the offset o of a joint
//    centre behind the surface (0: the thesis's ground truth was annotated
//    on the depth surface; our synthetic joints are anatomical centres).
//  - |x| is exact in the discrete search; the continuous polish uses
//    sqrt(x² + ε²) - ε (`soft_abs`, ε > 0) so gradients exist at 0.
// Every term has an analytic gradient (tests check them numerically).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "io/calibration.h"
#include "stages/fusion/fusion.h"
#include "stages/mv_refine/confidence.h"
#include "stages/mv_refine/part_lengths.h"

namespace orpose::mvrefine {

struct ViewInput {
  const CameraCalibration* camera = nullptr;  // required; must outlive the energy
  cv::Mat depth;  // CV_32FC1 metres, camera image size, NaN or <= 0 invalid; empty = no Φdepth from this view
  std::array<std::shared_ptr<const ConfidenceMap>, kNumJoints> conf{};  // null = no Φconf for that joint
};

struct EnergyOptions {
  double lambda_conf = 2;            // λ1 (§6.3.3)
  double lambda_depth = 0.5;         // λ2 (§6.3.3)
  double depth_truncation_m = 0.5;   // τ: cap of one view's |D - Z|, and the cost of a pixel without depth
  double lambda_length = 1;          // weight of Ψ (eq. 6.2 has none: 1)
  double distance_unit_m = 1;        // Φdepth and Ψ count distances in this unit (0.01: centimetres)
  double depth_offset_m = 0;         // expected depth of a joint behind the surface the camera sees
  PartLengths lengths = DefaultPartLengths();  // μ
};

struct UnaryTerms {
  double conf = 0;   // Φconf (unweighted)
  double depth = 0;  // Φdepth (unweighted)
  int conf_views = 0, depth_views = 0;  // views that contributed
};

class MultiViewEnergy {
 public:
  MultiViewEnergy(std::vector<ViewInput> views, const EnergyOptions& options);

  // λ1 Φconf + λ2 Φdepth of joint `joint` at room point P; `grad` (may be
  // null) gets dE/dP. `soft_abs` = ε of the smooth |.| (0 = exact).
  double Unary(int joint, const Eigen::Vector3d& P, double soft_abs = 0, UnaryTerms* terms = nullptr,
               Eigen::Vector3d* grad = nullptr) const;
  // Ψ between joint `child` and its tree parent; gradients may be null.
  double Pairwise(int child, const Eigen::Vector3d& P_child, const Eigen::Vector3d& P_parent, double soft_abs = 0,
                  Eigen::Vector3d* g_child = nullptr, Eigen::Vector3d* g_parent = nullptr) const;
  // E over the present joints and the tree edges with both ends present.
  double Total(const fusion::Joints3& joints, double soft_abs = 0) const;

  // From now on joint j's unary sums only the views in which joints[j]
  // projects into the image (in front of the camera): the views that see
  // it where refinement starts. Without this, a camera that does not see a
  // joint would reward moving it into its field of view onto any surface
  // (Φdepth < τ) or any other person's part (Φconf < 1).
  void UseViewsSeeing(const fusion::Joints3& joints);

  const EnergyOptions& options() const { return options_; }
  int num_views() const { return static_cast<int>(views_.size()); }
  const ViewInput& view(int v) const { return views_[v].in; }

 private:
  struct View {
    ViewInput in;
    Eigen::Matrix3d R;  // room -> camera
    Eigen::Vector3d t;
    bool pinhole = true;  // no distortion applied: analytic Jacobian
  };
  // Pixel, camera depth and their derivatives w.r.t. the room point; false behind the camera.
  bool Project(const View& v, const Eigen::Vector3d& P, Eigen::Vector2d* uv, Eigen::Matrix<double, 2, 3>* J,
               double* z, Eigen::RowVector3d* dz) const;
  std::vector<View> views_;
  std::array<std::vector<char>, kNumJoints> sees_;  // per joint, per view; empty = all views
  EnergyOptions options_;
};

// Bilinear depth at (u, v) with its pixel gradient (see the header); false
// when none of the 4 neighbours is valid or (u, v) is off the image.
bool SampleDepth(const cv::Mat& depth, double u, double v, double* d, double* du, double* dv);

// |x| (eps = 0) or sqrt(x² + eps²) - eps, and its derivative.
double SoftAbs(double x, double eps, double* dx);

}  // namespace orpose::mvrefine
