// conf(p_2D) of Φconf (eq. 6.3): a part's detection confidence in [0, 1] at
// an image location, pluggable per view and joint.
//
// The thesis reads conf from the distance transform (Felzenszwalb &
// Huttenlocher's generalised DT) of a ConvNet's sigmoid score maps, "to
// provide a smooth cost function ... necessary to avoid local minima". Ours
// (ScoreMapConfidence): the part templates' score maps of one pyramid level
// (stages/pose3dps/score_maps.h), max over the joint's mixtures, Platt-scaled
// into probabilities (platt.h), then the max-form DT
//   conf[p] = max_q prob[q] - dt_quad * |p - q|^2     (cells; stays in [0, 1])
// (stages/pose3dps/distance_transform.h Gdt2D). Reading it at a pixel is
// bilinear between cell centres (state_space.h geometry: cell (r, c) is
// centred on u = (c + 0.5) * stride - 0.5, stride = cell_size / scale), so
// the continuous polish sees a piecewise-linear, differentiable-almost-
// everywhere map; within half a cell of the grid's border the nearest row /
// column is used, farther out conf is 0 (nothing detected there).
//
// Cells without a finite score (-inf where the depth-guided pyramid did not
// evaluate, stages/part_scoring/eval_mask.h; NaN) have probability 0 before
// the DT: nothing was detected there, so only the DT's spread from evaluated
// neighbours gives them confidence.
//
// A later scorer (a network) or a test plugs in another ConfidenceMap; the
// energy only calls At().
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "stages/mv_refine/platt.h"

namespace orpose {
struct ScoreMaps;
}

namespace orpose::mvrefine {

class ConfidenceMap {
 public:
  virtual ~ConfidenceMap() = default;
  // conf at image pixel (u, v) in [0, 1]; du, dv (may be null) its derivatives.
  virtual double At(double u, double v, double* du, double* dv) const = 0;
};

// Values on a cell grid (CV_32FC1 or CV_64FC1, rows x cols) read bilinearly.
class CellGridConfidence : public ConfidenceMap {
 public:
  CellGridConfidence(cv::Mat values, double stride_px);
  double At(double u, double v, double* du, double* dv) const override;
  const cv::Mat& values() const { return values_; }  // CV_64FC1
  double stride_px() const { return stride_; }

 private:
  cv::Mat values_;
  double stride_;
};

// prob = Platt(max over `mixture_maps`), then the max-form DT with `dt_quad`
// (confidence lost per squared cell; 0 = no DT). Maps are CV_32FC1 of one size.
std::shared_ptr<CellGridConfidence> ScoreMapConfidence(const std::vector<cv::Mat>& mixture_maps, double stride_px,
                                                       const PlattParams& platt, double dt_quad);

// The level of `maps` whose scale is nearest `scale` (in log scale).
int NearestLevel(const ScoreMaps& maps, double scale);

}  // namespace orpose::mvrefine
