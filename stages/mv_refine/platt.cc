#include "stages/mv_refine/platt.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "stages/mv_refine/format_json.h"

namespace orpose::mvrefine {
namespace {
using nlohmann::json;

// Lin et al.'s objective: sum_i t_i (A f_i + B) + log(1 + exp(-(A f_i + B))), stably.
double Objective(const std::vector<double>& f, const std::vector<double>& t, double A, double B) {
  double v = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    const double fApB = f[i] * A + B;
    v += fApB >= 0 ? t[i] * fApB + std::log1p(std::exp(-fApB)) : (t[i] - 1) * fApB + std::log1p(std::exp(fApB));
  }
  return v;
}

Status ParamsFrom(const json& j, const std::string& path, const std::string& where, PlattParams* p) {
  if (!j.is_object() || !j.contains("A") || !j["A"].is_number() || !j.contains("B") || !j["B"].is_number()) {
    return Status::Error("'" + path + "': field '" + where + "': expected numbers A and B");
  }
  p->A = j["A"].get<double>();
  p->B = j["B"].get<double>();
  if (!std::isfinite(p->A) || !std::isfinite(p->B)) {
    return Status::Error("'" + path + "': field '" + where + "': A and B must be finite");
  }
  return Status::Ok();
}

}  // namespace

double PlattParams::Probability(double s) const {
  if (!std::isfinite(s)) return s > 0 ? (A < 0 ? 1.0 : 0.0) : (A < 0 ? 0.0 : 1.0);
  const double x = A * s + B;
  return x >= 0 ? std::exp(-x) / (1 + std::exp(-x)) : 1 / (1 + std::exp(x));
}

Status FitPlatt(const std::vector<double>& f, const std::vector<int>& labels, const PlattFitOptions& o,
                PlattFitResult* out) {
  if (f.size() != labels.size()) return Status::Error("Platt fit: scores and labels differ in length");
  if (f.empty()) return Status::Error("Platt fit: no samples");
  double prior1 = 0, prior0 = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    if (!std::isfinite(f[i])) return Status::Error("Platt fit: score " + std::to_string(i) + " is not finite");
    if (labels[i] != 0 && labels[i] != 1) return Status::Error("Platt fit: labels must be 0 or 1");
    (labels[i] ? prior1 : prior0) += 1;
  }
  if (prior1 == 0 || prior0 == 0) return Status::Error("Platt fit: needs positive and negative samples");
  const double hi = (prior1 + 1) / (prior1 + 2), lo = 1 / (prior0 + 2);
  std::vector<double> t(f.size());
  for (size_t i = 0; i < f.size(); ++i) t[i] = labels[i] ? hi : lo;
  double A = 0, B = std::log((prior0 + 1) / (prior1 + 1));
  double fval = Objective(f, t, A, B);
  PlattFitResult r;
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    double h11 = o.sigma, h22 = o.sigma, h21 = 0, g1 = 0, g2 = 0;
    for (size_t i = 0; i < f.size(); ++i) {
      const double fApB = f[i] * A + B;
      double p, q;
      if (fApB >= 0) {
        p = std::exp(-fApB) / (1 + std::exp(-fApB));
        q = 1 / (1 + std::exp(-fApB));
      } else {
        p = 1 / (1 + std::exp(fApB));
        q = std::exp(fApB) / (1 + std::exp(fApB));
      }
      const double d2 = p * q;
      h11 += f[i] * f[i] * d2;
      h22 += d2;
      h21 += f[i] * d2;
      const double d1 = t[i] - p;
      g1 += f[i] * d1;
      g2 += d1;
    }
    if (std::abs(g1) < o.epsilon && std::abs(g2) < o.epsilon) {
      r.converged = true;
      break;
    }
    const double det = h11 * h22 - h21 * h21;
    const double dA = -(h22 * g1 - h21 * g2) / det;
    const double dB = -(-h21 * g1 + h11 * g2) / det;
    const double gd = g1 * dA + g2 * dB;
    double step = 1;
    while (step >= o.min_step) {
      const double nA = A + step * dA, nB = B + step * dB;
      const double nf = Objective(f, t, nA, nB);
      if (nf < fval + 1e-4 * step * gd) {
        A = nA;
        B = nB;
        fval = nf;
        break;
      }
      step /= 2;
    }
    if (step < o.min_step) break;  // Lin et al.: "line search fails"
  }
  r.params = {A, B};
  r.neg_log_likelihood = fval;
  *out = r;
  return Status::Ok();
}

Status ReadPlattFile(const std::string& path, PlattCalibration* out) {
  json j;
  ORPOSE_RETURN_IF_ERROR(ReadFormatJson(path, "orpose.platt", 1, &j));
  PlattCalibration c;
  ORPOSE_RETURN_IF_ERROR(ParamsFrom(j, path, "(top level)", &c.global));
  if (j.contains("joints")) {
    if (!j["joints"].is_object()) return Status::Error("'" + path + "': field 'joints': expected an object");
    for (const auto& [name, v] : j["joints"].items()) {
      const int k = JointIndex(name);
      if (k < 0) return Status::Error("'" + path + "': field 'joints." + name + "': not an MVOR joint name");
      ORPOSE_RETURN_IF_ERROR(ParamsFrom(v, path, "joints." + name, &c.joints[k]));
      c.has_joint[k] = true;
    }
  }
  if (j.contains("source") && j["source"].is_string()) c.source = j["source"].get<std::string>();
  *out = c;
  return Status::Ok();
}

Status WritePlattFile(const std::string& path, const PlattCalibration& c) {
  json j = {{"format", "orpose.platt"}, {"version", 1}, {"A", c.global.A}, {"B", c.global.B}, {"source", c.source}};
  json joints = json::object();
  for (int k = 0; k < kNumJoints; ++k) {
    if (c.has_joint[k]) joints[kJointNames[k]] = {{"A", c.joints[k].A}, {"B", c.joints[k].B}};
  }
  if (!joints.empty()) j["joints"] = joints;
  return WriteFileAtomic(path, j.dump(1) + "\n");
}

}  // namespace orpose::mvrefine
