#include "stages/pose3dps/pairwise.h"

#include <cmath>

namespace orpose {

const char* PairwiseTypeName(PairwiseType type) {
  switch (type) {
    case PairwiseType::kPsi2D: return "psi2d";
    case PairwiseType::kPsi3D1: return "psi3d_1";
    case PairwiseType::kPsi3D2: return "psi3d_2";
    case PairwiseType::kPsi3D3: return "psi3d_3";
    case PairwiseType::kPsi3D4: return "psi3d_4";
  }
  return "?";
}

bool ParsePairwiseType(const std::string& name, PairwiseType* type) {
  for (PairwiseType t : {PairwiseType::kPsi2D, PairwiseType::kPsi3D1, PairwiseType::kPsi3D2,
                         PairwiseType::kPsi3D3, PairwiseType::kPsi3D4}) {
    if (name == PairwiseTypeName(t)) {
      *type = t;
      return true;
    }
  }
  return false;
}

int PsiDims(PairwiseType type) {
  switch (type) {
    case PairwiseType::kPsi2D: return 4;
    case PairwiseType::kPsi3D1: return 6;
    case PairwiseType::kPsi3D2: return 7;
    case PairwiseType::kPsi3D3: return 4;
    case PairwiseType::kPsi3D4: return 5;
  }
  return 0;
}

bool IsPsi3D(PairwiseType type) { return type != PairwiseType::kPsi2D; }

PsiVector EvalPsi(PairwiseType type, const Displacement& d, const DisplacementMean& m) {
  const double dc = d.dc - m.ac, dr = d.dr - m.ar;
  const double dx = d.dx - m.ax, dy = d.dy - m.ay, dz = d.dz - m.az;
  // d3D = ||[dx, dy, dz]|| - a_ij on the raw displacement (§5.2.4).
  const double d3 = std::sqrt(d.dx * d.dx + d.dy * d.dy + d.dz * d.dz) - m.length;
  switch (type) {
    case PairwiseType::kPsi2D: return {dc, dc * dc, dr, dr * dr, 0, 0, 0};
    case PairwiseType::kPsi3D1: return {dx, dx * dx, dy, dy * dy, dz, dz * dz, 0};       // eq. 5.4
    case PairwiseType::kPsi3D2: return {std::fabs(d3), dx, dx * dx, dy, dy * dy, dz, dz * dz};  // eq. 5.5
    case PairwiseType::kPsi3D3: return {std::fabs(d3), dx, dy, dz, 0, 0, 0};            // eq. 5.6
    case PairwiseType::kPsi3D4: return {std::fabs(d3), dc, dc * dc, dr, dr * dr, 0, 0};  // eq. 5.7
  }
  return {};
}

double DeformationScore(PairwiseType type, const double* w, const Displacement& d,
                        const DisplacementMean& m) {
  const PsiVector psi = EvalPsi(type, d, m);
  double s = 0;
  for (int k = 0; k < PsiDims(type); ++k) s += w[k] * psi[k];
  return s;
}

DeformationTerms DeformationTerms::Make(PairwiseType type, const double* w, const DisplacementMean& m) {
  DeformationTerms t;
  // w1 (d - a) + w2 (d - a)^2 = w2 d^2 + (w1 - 2 w2 a) d + (w2 a^2 - w1 a).
  auto axis = [&t](double w1, double w2, double a, double* lin, double* quad) {
    *quad = w2;
    *lin = w1 - 2 * w2 * a;
    t.c += w2 * a * a - w1 * a;
  };
  switch (type) {
    case PairwiseType::kPsi2D: break;
    case PairwiseType::kPsi3D1:  // [dx, dx^2, dy, dy^2, dz, dz^2]
      axis(w[0], w[1], m.ax, &t.x1, &t.x2);
      axis(w[2], w[3], m.ay, &t.y1, &t.y2);
      axis(w[4], w[5], m.az, &t.z1, &t.z2);
      break;
    case PairwiseType::kPsi3D2:  // [|d3D|, dx, dx^2, dy, dy^2, dz, dz^2]
      t.w_len = w[0];
      t.len = m.length;
      axis(w[1], w[2], m.ax, &t.x1, &t.x2);
      axis(w[3], w[4], m.ay, &t.y1, &t.y2);
      axis(w[5], w[6], m.az, &t.z1, &t.z2);
      break;
    case PairwiseType::kPsi3D3:  // [|d3D|, dx, dy, dz]: w (d - a) = w d - w a
      t.w_len = w[0];
      t.len = m.length;
      t.x1 = w[1];
      t.y1 = w[2];
      t.z1 = w[3];
      t.c = -(w[1] * m.ax + w[2] * m.ay + w[3] * m.az);
      break;
    case PairwiseType::kPsi3D4:  // [|d3D|, dc, dc^2, dr, dr^2]
      t.w_len = w[0];
      t.len = m.length;
      t.wc1 = w[1];
      t.wc2 = w[2];
      t.ac = m.ac;
      t.wr1 = w[3];
      t.wr2 = w[4];
      t.ar = m.ar;
      break;
  }
  return t;
}

}  // namespace orpose
