#include "stages/fusion/fusion.h"

#include <algorithm>
#include <cmath>

#include "io/status.h"

namespace orpose::fusion {
namespace {

struct Member {
  const ViewSkeleton* s;
  bool flipped;
};

struct Cluster {
  std::vector<Member> members;
  Joints3 mean = MissingJoints();
  bool alive = true;
};

Joints3 MemberJoints(const Member& m) { return m.flipped ? MirrorLabels(m.s->room) : m.s->room; }

Joints3 MeanOf(const std::vector<Member>& members) {
  Joints3 out = MissingJoints();
  for (int j = 0; j < kNumJoints; ++j) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const Member& m : members) {
      const Joints3 mj = MemberJoints(m);
      if (!Has(mj, j)) continue;
      sum += mj[j];
      ++n;
    }
    if (n) out[j] = sum / n;
  }
  return out;
}

bool ShareView(const Cluster& a, const Cluster& b) {
  for (const Member& x : a.members)
    for (const Member& y : b.members)
      if (x.s->view == y.s->view) return true;
  return false;
}

// The head/neck distance of two clusters when they may merge; -1 otherwise.
double MergeDistance(const Cluster& a, const Cluster& b, double limit) {
  if (!Has(a.mean, kHead) || !Has(a.mean, kNeck) || !Has(b.mean, kHead) || !Has(b.mean, kNeck)) return -1;
  const double dh = (a.mean[kHead] - b.mean[kHead]).norm();
  const double dn = (a.mean[kNeck] - b.mean[kNeck]).norm();
  if (!(dh < limit && dn < limit)) return -1;
  return 0.5 * (dh + dn);
}

}  // namespace

Joints3 MissingJoints() {
  Joints3 j;
  j.fill(Eigen::Vector3d::Constant(kMissing));
  return j;
}

std::array<Eigen::Vector2d, kNumJoints> MissingPixels() {
  std::array<Eigen::Vector2d, kNumJoints> p;
  p.fill(Eigen::Vector2d::Constant(kMissing));
  return p;
}

Joints3 MirrorLabels(const Joints3& j) {
  Joints3 out = j;
  for (const auto& [l, r] : kLeftRightPairs) std::swap(out[l], out[r]);
  return out;
}

bool SidesSwapped(const Joints3& a, const Joints3& b) {
  for (const auto& [l, r] : kLeftRightPairs) {
    if (!Has(a, l) || !Has(a, r) || !Has(b, l) || !Has(b, r)) continue;
    const double keep = (a[l] - b[l]).norm() + (a[r] - b[r]).norm();
    const double swap = (a[l] - b[r]).norm() + (a[r] - b[l]).norm();
    return swap < keep;
  }
  return false;
}

std::vector<FusedSkeleton> FuseSkeletons(std::vector<ViewSkeleton> skeletons, const FusionOptions& options,
                                         FusionStats* stats) {
  FusionStats st;
  // Per-view selection: score descending, file order on ties.
  std::stable_sort(skeletons.begin(), skeletons.end(), [](const ViewSkeleton& a, const ViewSkeleton& b) {
    if (a.view != b.view) return a.view < b.view;
    return a.score > b.score;
  });
  std::vector<ViewSkeleton> kept;
  for (size_t i = 0; i < skeletons.size(); ++i) {
    const ViewSkeleton& s = skeletons[i];
    if (!(s.score >= options.min_score)) continue;
    int rank = 0;
    for (const ViewSkeleton& k : kept) rank += k.view == s.view;
    if (options.max_per_view > 0 && rank >= options.max_per_view) continue;
    kept.push_back(s);
  }
  st.candidates = static_cast<int>(kept.size());

  std::vector<Cluster> clusters;
  for (const ViewSkeleton& s : kept) {
    Cluster c;
    c.members.push_back({&s, false});
    c.mean = s.room;
    clusters.push_back(std::move(c));
  }
  for (;;) {
    int best_a = -1, best_b = -1;
    double best = 0;
    for (size_t a = 0; a < clusters.size(); ++a) {
      if (!clusters[a].alive) continue;
      for (size_t b = a + 1; b < clusters.size(); ++b) {
        if (!clusters[b].alive || ShareView(clusters[a], clusters[b])) continue;
        const double d = MergeDistance(clusters[a], clusters[b], options.merge_distance_m);
        if (d < 0) continue;
        if (best_a < 0 || d < best) {
          best = d;
          best_a = static_cast<int>(a);
          best_b = static_cast<int>(b);
        }
      }
    }
    if (best_a < 0) break;
    Cluster& A = clusters[best_a];
    Cluster& B = clusters[best_b];
    const bool swap = SidesSwapped(A.mean, B.mean);
    for (Member m : B.members) {
      if (swap) m.flipped = !m.flipped;
      A.members.push_back(m);
    }
    B.alive = false;
    B.members.clear();
    A.mean = MeanOf(A.members);
    ++st.merges;
  }

  std::vector<FusedSkeleton> out;
  for (Cluster& c : clusters) {
    if (!c.alive) continue;
    if (c.members.size() > 1) {
      int keep = 0, swap = 0;
      for (const Member& m : c.members) (m.flipped ? swap : keep)++;
      bool flip_all = swap > keep;
      if (swap == keep) {
        ++st.ties;
        const Member* top = &c.members[0];
        for (const Member& m : c.members) {
          if (m.s->score > top->s->score || (m.s->score == top->s->score && m.s->view < top->s->view)) top = &m;
        }
        flip_all = top->flipped;
      }
      if (flip_all)
        for (Member& m : c.members) m.flipped = !m.flipped;
    }
    FusedSkeleton f;
    f.room = MeanOf(c.members);
    double sum = 0, mx = -std::numeric_limits<double>::infinity();
    for (const Member& m : c.members) {
      f.support.push_back({m.s->view, m.s->camera, m.s->candidate, m.s->score, m.s->level, m.s->scale, m.flipped});
      st.flips += m.flipped;
      sum += m.s->score;
      mx = std::max(mx, m.s->score);
    }
    std::sort(f.support.begin(), f.support.end(), [](const Support& a, const Support& b) { return a.view < b.view; });
    if (options.score == "sum") {
      f.score = sum;
    } else if (options.score == "mean") {
      f.score = sum / c.members.size();
    } else {
      ORPOSE_CHECK(options.score == "max");
      f.score = mx;
    }
    out.push_back(std::move(f));
  }
  // Score descending; the first member's (view, candidate) on ties.
  std::stable_sort(out.begin(), out.end(), [](const FusedSkeleton& a, const FusedSkeleton& b) {
    return a.score > b.score;
  });
  if (stats) *stats = st;
  return out;
}

}  // namespace orpose::fusion
