#include "stages/rf_prior/prior_features.h"

#include "io/joints.h"
#include "io/status.h"

namespace orpose::rfprior {

int PairIndex(int a, int b) {
  ORPOSE_CHECK(0 <= a && a < b && b < kNumJoints);
  // Pairs before row a: sum_{r < a} (n - 1 - r).
  return a * (2 * kNumJoints - a - 1) / 2 + (b - a - 1);
}

std::vector<std::string> FeatureNames(int layer) {
  static const char* kAxes[3] = {"x", "y", "z"};
  std::vector<std::string> names;
  for (int j = 0; j < kNumJoints; ++j) {
    for (int c = 0; c < 3; ++c) names.push_back(std::string(kJointNames[j]) + "." + kAxes[c]);
  }
  for (int a = 0; a < kNumJoints; ++a) {
    for (int b = a + 1; b < kNumJoints; ++b) {
      for (int c = 0; c < 3; ++c) {
        names.push_back(std::string("disp.") + kJointNames[a] + "-" + kJointNames[b] + "." + kAxes[c]);
      }
    }
  }
  names.push_back("score");
  for (int j = 0; j < kNumJoints; ++j) names.push_back(std::string("present.") + kJointNames[j]);
  if (layer >= 2) names.push_back("context");
  return names;
}

void BaseFeatures(const PriorSkeleton& s, float* out) {
  for (int j = 0; j < kNumJoints; ++j) {
    const bool has = fusion::Has(s.room, j);
    for (int c = 0; c < 3; ++c) {
      out[kPositionOffset + 3 * j + c] = has ? static_cast<float>(s.room[j][c]) : kMissingFeature;
    }
    out[kPresentOffset + j] = has ? 1.0f : 0.0f;
  }
  for (int a = 0; a < kNumJoints; ++a) {
    for (int b = a + 1; b < kNumJoints; ++b) {
      const bool has = fusion::Has(s.room, a) && fusion::Has(s.room, b);
      const int at = kDisplacementOffset + 3 * PairIndex(a, b);
      for (int c = 0; c < 3; ++c) {
        out[at + c] = has ? static_cast<float>(s.room[b][c] - s.room[a][c]) : kMissingFeature;
      }
    }
  }
  out[kScoreIndex] = static_cast<float>(s.score);
}

const char* MirrorAxisName(MirrorAxis a) {
  switch (a) {
    case MirrorAxis::kNone: return "none";
    case MirrorAxis::kX: return "x";
    case MirrorAxis::kY: return "y";
  }
  return "?";
}

bool ParseMirrorAxis(const std::string& name, MirrorAxis* out) {
  for (MirrorAxis a : {MirrorAxis::kNone, MirrorAxis::kX, MirrorAxis::kY}) {
    if (name == MirrorAxisName(a)) {
      *out = a;
      return true;
    }
  }
  return false;
}

PriorSkeleton FlipSkeleton(const PriorSkeleton& s, MirrorAxis axis) {
  PriorSkeleton out;
  out.score = s.score;
  for (int j = 0; j < kNumJoints; ++j) {
    Eigen::Vector3d p = s.room[j];
    if (axis == MirrorAxis::kX) p.x() = -p.x();
    if (axis == MirrorAxis::kY) p.y() = -p.y();
    out.room[MirrorJoint(j)] = p;
  }
  return out;
}

}  // namespace orpose::rfprior
