#include "stages/mv_refine/energy.h"

#include <cmath>

#include "io/status.h"

namespace orpose::mvrefine {

double SoftAbs(double x, double eps, double* dx) {
  if (eps <= 0) {
    if (dx) *dx = x > 0 ? 1 : (x < 0 ? -1 : 0);
    return std::abs(x);
  }
  const double r = std::sqrt(x * x + eps * eps);
  if (dx) *dx = x / r;
  return r - eps;
}

bool SampleDepth(const cv::Mat& depth, double u, double v, double* d, double* du, double* dv) {
  *du = *dv = 0;
  if (!(u >= 0 && v >= 0 && u <= depth.cols - 1 && v <= depth.rows - 1)) return false;
  const int c0 = std::min(static_cast<int>(u), std::max(depth.cols - 2, 0));
  const int r0 = std::min(static_cast<int>(v), std::max(depth.rows - 2, 0));
  const int c1 = std::min(c0 + 1, depth.cols - 1), r1 = std::min(r0 + 1, depth.rows - 1);
  const double fx = u - c0, fy = v - r0;
  const double z[4] = {depth.at<float>(r0, c0), depth.at<float>(r0, c1), depth.at<float>(r1, c0),
                       depth.at<float>(r1, c1)};
  bool all = true;
  for (double x : z) all = all && std::isfinite(x) && x > 0;
  if (all) {
    const double top = z[0] + fx * (z[1] - z[0]), bottom = z[2] + fx * (z[3] - z[2]);
    *d = top + fy * (bottom - top);
    *du = (1 - fy) * (z[1] - z[0]) + fy * (z[3] - z[2]);
    *dv = bottom - top;
    return true;
  }
  // The nearest valid neighbour (ties: the first in row-major order).
  const double w[4] = {(fx * fx + fy * fy), ((1 - fx) * (1 - fx) + fy * fy), (fx * fx + (1 - fy) * (1 - fy)),
                       ((1 - fx) * (1 - fx) + (1 - fy) * (1 - fy))};
  int best = -1;
  for (int k = 0; k < 4; ++k) {
    if (std::isfinite(z[k]) && z[k] > 0 && (best < 0 || w[k] < w[best])) best = k;
  }
  if (best < 0) return false;
  *d = z[best];
  return true;
}

MultiViewEnergy::MultiViewEnergy(std::vector<ViewInput> views, const EnergyOptions& options) : options_(options) {
  for (ViewInput& in : views) {
    ORPOSE_CHECK(in.camera != nullptr);
    ORPOSE_CHECK(in.depth.empty() || in.depth.type() == CV_32FC1);
    View v;
    const Eigen::Isometry3d room_to_cam = in.camera->cam_to_room.inverse(Eigen::Isometry);
    v.R = room_to_cam.linear();
    v.t = room_to_cam.translation();
    v.pinhole = !in.camera->apply_distortion || in.camera->distortion.empty();
    v.in = std::move(in);
    views_.push_back(std::move(v));
  }
}

bool MultiViewEnergy::Project(const View& v, const Eigen::Vector3d& P, Eigen::Vector2d* uv,
                              Eigen::Matrix<double, 2, 3>* J, double* z, Eigen::RowVector3d* dz) const {
  const Eigen::Vector3d p = v.R * P + v.t;
  *z = p.z();
  *dz = v.R.row(2);
  if (!(p.z() > 1e-6)) return false;
  const Eigen::Matrix3d& K = v.in.camera->K;
  if (v.pinhole) {
    const double iz = 1 / p.z();
    (*uv) << K(0, 0) * p.x() * iz + K(0, 1) * p.y() * iz + K(0, 2), K(1, 1) * p.y() * iz + K(1, 2);
    Eigen::Matrix<double, 2, 3> Jc;
    Jc << K(0, 0) * iz, K(0, 1) * iz, -(K(0, 0) * p.x() + K(0, 1) * p.y()) * iz * iz, 0, K(1, 1) * iz,
        -K(1, 1) * p.y() * iz * iz;
    *J = Jc * v.R;
    return true;
  }
  // Distortion applied: the calibration's projection, Jacobian by central differences.
  *uv = v.in.camera->ProjectCamera(p);
  if (!uv->allFinite()) return false;
  const double h = 1e-6;
  Eigen::Matrix<double, 2, 3> Jc;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = h;
    Jc.col(a) = (v.in.camera->ProjectCamera(p + e) - v.in.camera->ProjectCamera(p - e)) / (2 * h);
  }
  *J = Jc * v.R;
  return true;
}

double MultiViewEnergy::Unary(int joint, const Eigen::Vector3d& P, double soft_abs, UnaryTerms* terms,
                              Eigen::Vector3d* grad) const {
  UnaryTerms t;
  Eigen::Vector3d g_conf = Eigen::Vector3d::Zero(), g_depth = Eigen::Vector3d::Zero();
  const double tau = options_.depth_truncation_m, unit = options_.distance_unit_m;
  const bool want_conf = options_.lambda_conf != 0, want_depth = options_.lambda_depth != 0;
  for (size_t vi = 0; vi < views_.size(); ++vi) {
    const View& v = views_[vi];
    if (!sees_[joint].empty() && !sees_[joint][vi]) continue;
    const ConfidenceMap* conf = want_conf ? v.in.conf[joint].get() : nullptr;
    const bool depth = want_depth && !v.in.depth.empty();
    if (!conf && !depth) continue;
    Eigen::Vector2d uv;
    Eigen::Matrix<double, 2, 3> J;
    double z;
    Eigen::RowVector3d dz;
    const bool in_front = Project(v, P, &uv, &J, &z, &dz);
    if (conf) {
      ++t.conf_views;
      double cu = 0, cv = 0;
      const double c = in_front ? conf->At(uv.x(), uv.y(), &cu, &cv) : 0.0;
      t.conf += 1 - c;
      if (in_front) g_conf -= (J.transpose() * Eigen::Vector2d(cu, cv));
    }
    if (depth) {
      ++t.depth_views;
      double d, du, dv;
      if (!in_front || !SampleDepth(v.in.depth, uv.x(), uv.y(), &d, &du, &dv)) {
        t.depth += tau / unit;
        continue;
      }
      double da;
      const double a = SoftAbs(d - z + options_.depth_offset_m, soft_abs, &da);
      if (a >= tau) {
        t.depth += tau / unit;
        continue;
      }
      t.depth += a / unit;
      g_depth += (da / unit) * (J.transpose() * Eigen::Vector2d(du, dv) - dz.transpose());
    }
  }
  if (terms) *terms = t;
  if (grad) *grad = options_.lambda_conf * g_conf + options_.lambda_depth * g_depth;
  return options_.lambda_conf * t.conf + options_.lambda_depth * t.depth;
}

double MultiViewEnergy::Pairwise(int child, const Eigen::Vector3d& Pc, const Eigen::Vector3d& Pp, double soft_abs,
                                 Eigen::Vector3d* g_child, Eigen::Vector3d* g_parent) const {
  ORPOSE_CHECK(kTreeParent[child] >= 0);
  const Eigen::Vector3d d = Pc - Pp;
  const double len = d.norm();
  double da;
  const double w = options_.lambda_length / options_.distance_unit_m;
  const double e = w * SoftAbs(len - options_.lengths.to_parent[child], soft_abs, &da);
  const Eigen::Vector3d g = len > 0 ? Eigen::Vector3d(w * da * d / len) : Eigen::Vector3d::Zero();
  if (g_child) *g_child = g;
  if (g_parent) *g_parent = -g;
  return e;
}

void MultiViewEnergy::UseViewsSeeing(const fusion::Joints3& joints) {
  for (int j = 0; j < kNumJoints; ++j) {
    sees_[j].assign(views_.size(), 0);
    if (!fusion::Has(joints, j)) continue;
    for (size_t vi = 0; vi < views_.size(); ++vi) {
      const CameraCalibration& c = *views_[vi].in.camera;
      const Eigen::Vector2d uv = c.Project(joints[j]);
      sees_[j][vi] = uv.allFinite() && uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() <= c.width - 0.5 &&
                     uv.y() <= c.height - 0.5;
    }
  }
}

double MultiViewEnergy::Total(const fusion::Joints3& joints, double soft_abs) const {
  double e = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!fusion::Has(joints, j)) continue;
    e += Unary(j, joints[j], soft_abs);
    const int p = kTreeParent[j];
    if (p >= 0 && fusion::Has(joints, p)) e += Pairwise(j, joints[j], joints[p], soft_abs);
  }
  return e;
}

}  // namespace orpose::mvrefine
