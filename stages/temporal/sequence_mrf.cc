#include "stages/temporal/sequence_mrf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "io/status.h"

namespace orpose::temporal {

bool TemporalEnergyParams::Check(std::string* why) const {
  for (double v : {lambda_k, lambda_t, beta, alpha, gamma}) {
    if (!std::isfinite(v) || v < 0) return *why = "energy parameters must be finite and >= 0", false;
  }
  if (!(alpha > 0)) return *why = "alpha must be > 0 (M(x) = x^2/(x^2+alpha^2), eq. 4.3)", false;
  if (!(gamma > 1)) {
    return *why = "gamma must be > 1 so that a confidence of 1 still penalises distance (eq. 4.4)", false;
  }
  return true;
}

double RobustError(double x, double alpha) { return x * x / (x * x + alpha * alpha); }

std::vector<double> DataTerm(const Eigen::Vector3d& position, const DisplacementLabels& labels,
                             const std::vector<Blob>& blobs, const TemporalEnergyParams& params) {
  std::vector<double> phi(labels.size(), params.beta);
  if (blobs.empty()) return phi;
  for (int i = 0; i < labels.size(); ++i) {
    const Eigen::Vector3d at = position + labels.d[i];
    double c = std::numeric_limits<double>::infinity();
    for (const Blob& b : blobs) c = std::min(c, (at - b.centroid).norm() * (params.gamma - b.confidence));
    phi[i] = params.robust_error ? RobustError(c, params.alpha) : c;
  }
  return phi;
}

std::string CheckSequenceInput(const SequenceMrfInput& in) {
  std::ostringstream os;
  const size_t nodes = static_cast<size_t>(std::max(0, in.num_parts)) * std::max(0, in.num_frames);
  if (in.num_parts < 1 || in.num_frames < 1) {
    os << "num_parts and num_frames must be >= 1, got " << in.num_parts << " and " << in.num_frames;
  } else if (in.parent.size() != static_cast<size_t>(in.num_parts) ||
             in.mean_length.size() != static_cast<size_t>(in.num_parts)) {
    os << "parent and mean_length need one entry per part (" << in.num_parts << ")";
  } else if (in.position.size() != nodes || in.blobs.size() != nodes) {
    os << "position and blobs need num_frames * num_parts = " << nodes << " entries";
  } else {
    for (int p = 0; p < in.num_parts; ++p) {
      // A tree: following parents from any part reaches a root in < num_parts steps.
      int q = p, steps = 0;
      while (q >= 0 && q < in.num_parts && steps <= in.num_parts) q = in.parent[q], ++steps;
      if (q != -1 || steps > in.num_parts) {
        os << "parent of part " << p << " does not lead to a root (-1): not a tree";
        break;
      }
    }
  }
  return os.str();
}

MrfProblem BuildSequenceMrf(const SequenceMrfInput& in, const TemporalEnergyParams& params,
                            std::shared_ptr<const DisplacementLabels> labels, PairwiseForm form) {
  ORPOSE_CHECK(CheckSequenceInput(in).empty());
  ORPOSE_CHECK(labels && labels->size() > 0);
  const auto zero = std::make_shared<const DisplacementLabels>(DisplacementLabels::Zero());
  const int np = in.num_parts, nf = in.num_frames;
  auto fixed = [&](int f) { return in.fix_first_last && (f == 0 || (in.fix_last && f == nf - 1)); };
  auto set_of = [&](int f) { return fixed(f) ? zero : labels; };
  MrfProblem mrf;
  for (int f = 0; f < nf; ++f) {
    for (int p = 0; p < np; ++p) {
      const int id = f * np + p;
      // A fixed node's data term is a constant; 0 keeps E comparable across fixings.
      mrf.AddNode(fixed(f) ? std::vector<double>{0.0} : DataTerm(in.position[id], *labels, in.blobs[id], params));
    }
  }
  auto add = [&](int s, int t, int fs, int ft, PairwiseKind kind, double weight, double mu) {
    auto fn = std::make_shared<DisplacementPairwise>(kind, weight, mu, in.position[s], set_of(fs), in.position[t],
                                                     set_of(ft), form == PairwiseForm::kDifferenceTable);
    if (form != PairwiseForm::kDense) {
      mrf.AddEdge(s, t, fn);
      return;
    }
    std::vector<double> table(static_cast<size_t>(fn->rows()) * fn->cols());
    for (int i = 0; i < fn->rows(); ++i) fn->Row(i, table.data() + static_cast<size_t>(i) * fn->cols());
    mrf.AddEdge(s, t, mrf.AddTable(fn->rows(), fn->cols(), std::move(table)));
  };
  for (int f = 0; f < nf; ++f) {
    for (int p = 0; p < np; ++p) {
      if (in.parent[p] >= 0) {
        add(f * np + in.parent[p], f * np + p, f, f, PairwiseKind::kKinematic, params.lambda_k, in.mean_length[p]);
      }
      if (f + 1 < nf) add(f * np + p, (f + 1) * np + p, f, f + 1, PairwiseKind::kTemporal, params.lambda_t, 0.0);
    }
  }
  return mrf;
}

}  // namespace orpose::temporal
