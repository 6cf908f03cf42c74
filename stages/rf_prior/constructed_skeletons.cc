#include "stages/rf_prior/constructed_skeletons.h"

#include <cmath>
#include <random>

#include "io/joints.h"

namespace orpose::rfprior {

PriorSkeleton UprightSkeleton(const Eigen::Vector2d& xy, double yaw, double scale) {
  // Body frame: f forward, l to the person's left, z up (metres at scale 1).
  struct J {
    int joint;
    double f, l, z;
  };
  static const J kBody[kNumJoints] = {
      {kHead, 0.02, 0, 1.62},          {kNeck, 0, 0, 1.48},
      {kLeftShoulder, 0, 0.19, 1.43},  {kRightShoulder, 0, -0.19, 1.43},
      {kLeftHip, 0, 0.12, 0.98},       {kRightHip, 0, -0.12, 0.98},
      {kLeftElbow, 0.08, 0.24, 1.15},  {kRightElbow, 0.08, -0.24, 1.15},
      {kLeftWrist, 0.3, 0.2, 1.0},     {kRightWrist, 0.3, -0.2, 1.0},
  };
  const Eigen::Vector2d f(std::cos(yaw), std::sin(yaw)), l(-std::sin(yaw), std::cos(yaw));
  PriorSkeleton s;
  s.score = 1;
  for (const J& j : kBody) {
    const Eigen::Vector2d p = xy + scale * (j.f * f + j.l * l);
    s.room[j.joint] = Eigen::Vector3d(p.x(), p.y(), scale * j.z);
  }
  return s;
}

std::vector<ConstructedSample> ConstructedSkeletons(int n, uint64_t seed, double valid_fraction) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> nd(0, 1);
  auto uni = [&](double a, double b) { return a + (b - a) * u(rng); };
  // A place to stand: beside the table (|y| in [0.6, 1.3]) or at an end.
  auto stand = [&]() {
    const double side = u(rng) < 0.5 ? -1 : 1;
    if (u(rng) < 0.75) return Eigen::Vector2d(uni(-1.2, 1.2), side * uni(0.6, 1.3));
    return Eigen::Vector2d(side * uni(1.3, 1.9), uni(-0.6, 0.6));
  };
  std::vector<ConstructedSample> out;
  for (int i = 0; i < n; ++i) {
    ConstructedSample c;
    const Eigen::Vector2d xy = stand();
    const double yaw = std::atan2(-xy.y(), -xy.x()) + uni(-0.5, 0.5);  // roughly facing the table
    PriorSkeleton s = UprightSkeleton(xy, yaw, uni(0.9, 1.1));
    if (u(rng) < valid_fraction) {
      c.valid = true;
      c.kind = "upright";
      s.score = 1.0 + 0.5 * nd(rng);
    } else {
      s.score = 0.7 + 0.5 * nd(rng);
      const int kind = static_cast<int>(u(rng) * 5);
      if (kind == 0) {
        c.kind = "floating";
        for (auto& p : s.room) p.z() += uni(0.5, 1.5);
      } else if (kind == 1) {
        c.kind = "sunk";
        for (auto& p : s.room) p.z() -= uni(0.5, 1.2);
      } else if (kind == 2) {
        c.kind = "wrong_lengths";
        const Eigen::Vector3d neck = s.room[kNeck];
        const double k = u(rng) < 0.5 ? uni(1.4, 2.4) : uni(0.35, 0.7);
        for (int j = 0; j < kNumJoints; ++j) {
          if (j != kNeck) s.room[j] = neck + k * (s.room[j] - neck);
        }
      } else if (kind == 3) {
        c.kind = "inverted";
        for (auto& p : s.room) p.z() = 1.7 - p.z();
      } else {
        c.kind = "scattered";
        for (auto& p : s.room) p = Eigen::Vector3d(uni(-3, 3), uni(-3, 3), uni(0, 2.5));
      }
    }
    for (int j = 0; j < kNumJoints; ++j) {
      s.room[j] += 0.03 * Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
      if (u(rng) < 0.1) s.room[j] = Eigen::Vector3d::Constant(fusion::kMissing);
    }
    c.skeleton = s;
    out.push_back(c);
  }
  return out;
}

}  // namespace orpose::rfprior
