#include "stages/temporal/sequence_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <queue>

#include <Eigen/Geometry>

#include "io/status.h"
#include "stages/temporal/displacement.h"

namespace orpose::temporal {
namespace {

// MVOR's tree rooted at the neck (synthetic_sequence.h uses the same).
constexpr int kParent[kNumJoints] = {1, -1, 1, 1, 1, 1, 2, 3, 6, 7};

// The default upright model of §4.2.2: standing, arms by the side; offsets
// from the neck in the person's frame (x right, y forward, z up), metres.
// Its part lengths are the means of MVOR's real 3D annotations
// (camma_mvor_2018.json, ~1060 skeletons): head-neck 0.12, neck-shoulder
// 0.19, neck-hip 0.51, shoulder-elbow 0.24, elbow-wrist 0.18 (MVOR's head
// joint sits ~12 cm above the neck, not at the top of the skull).
const std::array<Eigen::Vector3d, kNumJoints> kUpright = {{
    {0, 0, 0.12},                                // head
    {0, 0, 0},                                   // neck
    {-0.19, 0, -0.02},  {0.19, 0, -0.02},        // shoulders
    {-0.11, 0, -0.498}, {0.11, 0, -0.498},       // hips
    {-0.20, 0, -0.26},  {0.20, 0, -0.26},        // elbows
    {-0.20, 0, -0.44},  {0.20, 0, -0.44},        // wrists
}};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Matrix3d Yaw(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// A given pose with its missing joints predicted by the rotated default model
// (§4.2.2 case 2), in tree order from the root. A missing root is placed
// from the first present joint (its default offset from the root taken back).
Pose3 FillFromDefault(const Pose3& given, double facing, int root) {
  const Eigen::Matrix3d R = Yaw(facing);
  const std::array<int, kNumJoints> parent = TrackerParents(root), order = TreeOrder(root);
  Pose3 out = given;
  if (!HasJoint(out, root)) {
    int any = -1;
    for (int j = 0; j < kNumJoints && any < 0; ++j) any = HasJoint(given, j) ? j : -1;
    ORPOSE_CHECK(any >= 0);  // a given pose has at least one joint
    out[root] = given[any] - R * (kUpright[any] - kUpright[root]);
  }
  for (int q : order) {
    if (q != root && !HasJoint(out, q)) out[q] = out[parent[q]] + R * (kUpright[q] - kUpright[parent[q]]);
  }
  return out;
}

bool HasAnyJoint(const Pose3& p) {
  for (int j = 0; j < kNumJoints; ++j) {
    if (HasJoint(p, j)) return true;
  }
  return false;
}

// The highest-confidence blob within `radius` of `at` (ties: the nearer,
// then the first); nullptr when none.
const Blob* BestBlobNear(const std::vector<Blob>& blobs, const Eigen::Vector3d& at, double radius) {
  const Blob* best = nullptr;
  double best_d = 0;
  for (const Blob& b : blobs) {
    const double d = (b.centroid - at).norm();
    if (!(d <= radius)) continue;
    if (!best || b.confidence > best->confidence || (b.confidence == best->confidence && d < best_d)) {
      best = &b;
      best_d = d;
    }
  }
  return best;
}

}  // namespace

void ScheduleOptions::Describe(OptionsDescriber& d) {
  d.Field("sampling", &sampling, "label set: dense L(n,s) cube or sparse (7 directions) (§4.2.3, thesis: dense)")
      .OneOf({"dense", "sparse"});
  d.Field("samples", &samples, "n: samples per direction (thesis: 1, i.e. L(1, 0.6), 27 labels)").Range(1, 10);
  d.Field("initial_radius_m", &initial_radius_m, "n * s of the first iteration, metres (thesis: 0.6)").Range(1e-3, 10);
  d.Field("shrink", &shrink, "the step s shrinks by this fraction per iteration (thesis: 0.2)").Range(0.01, 0.99);
  d.Field("min_radius_m", &min_radius_m, "stop once n * s is below this, metres (thesis: 0.05)").Range(1e-4, 10);
}

bool ScheduleOptions::Check(std::string* why) const {
  if (sampling != "dense" && sampling != "sparse") return *why = "sampling must be dense or sparse", false;
  if (samples < 1) return *why = "samples must be >= 1", false;
  if (!(initial_radius_m > 0) || !(min_radius_m > 0) || !std::isfinite(initial_radius_m)) {
    return *why = "initial_radius_m and min_radius_m must be > 0", false;
  }
  if (!(shrink > 0 && shrink < 1)) return *why = "shrink must be in (0, 1) so that the schedule ends", false;
  if (min_radius_m > initial_radius_m) {
    return *why = "min_radius_m exceeds initial_radius_m: the schedule would run no iteration", false;
  }
  return true;
}

bool TrackerOptions::Check(std::string* why) const {
  if (!(theta_m > 0) || !std::isfinite(theta_m)) return *why = "theta_m must be > 0 (§4.2.1)", false;
  if (!(part_neighbourhood > 0) || !std::isfinite(part_neighbourhood)) {
    return *why = "part_neighbourhood must be > 0", false;
  }
  if (root < 0 || root >= kNumJoints) return *why = "root must be a joint index 0..9", false;
  if (!mean_length_m.empty() && mean_length_m.size() != static_cast<size_t>(kNumJoints)) {
    return *why = "mean_length_m needs one length per joint (10) or none", false;
  }
  for (double m : mean_length_m) {
    if (!(m >= 0) || !std::isfinite(m)) return *why = "mean_length_m must be finite and >= 0", false;
  }
  std::string sub;
  if (!energy.Check(&sub)) return *why = "energy: " + sub, false;
  if (!schedule.Check(&sub)) return *why = "schedule: " + sub, false;
  if (!trws.Check(&sub)) return *why = "trws: " + sub, false;
  return true;
}

std::array<int, kNumJoints> TrackerParents(int root) {
  ORPOSE_CHECK(root >= 0 && root < kNumJoints);
  std::array<int, kNumJoints> parent;
  parent.fill(-2);
  parent[root] = -1;
  std::queue<int> open;
  open.push(root);
  while (!open.empty()) {
    const int a = open.front();
    open.pop();
    for (int b = 0; b < kNumJoints; ++b) {  // neighbours of a in the undirected tree, by index
      if ((kParent[b] == a || kParent[a] == b) && parent[b] == -2) {
        parent[b] = a;
        open.push(b);
      }
    }
  }
  return parent;
}

std::array<int, kNumJoints> TreeOrder(int root) {
  const std::array<int, kNumJoints> parent = TrackerParents(root);
  std::array<int, kNumJoints> order;
  int n = 0, head = 0;
  order[n++] = root;
  while (head < n) {
    const int a = order[head++];
    for (int b = 0; b < kNumJoints; ++b) {
      if (parent[b] == a) order[n++] = b;
    }
  }
  return order;
}

std::vector<double> DefaultMeanLengths(int root) {
  const std::array<int, kNumJoints> parent = TrackerParents(root);
  std::vector<double> mu(kNumJoints, 0.0);
  for (int q = 0; q < kNumJoints; ++q) mu[q] = parent[q] < 0 ? 0.0 : (kUpright[q] - kUpright[parent[q]]).norm();
  return mu;
}

const std::array<Eigen::Vector3d, kNumJoints>& DefaultUprightOffsets() { return kUpright; }

std::vector<double> MeanLengthsFromPoses(const std::vector<Pose3>& poses, int root) {
  const std::array<int, kNumJoints> parent = TrackerParents(root);
  std::vector<double> mu = DefaultMeanLengths(root);
  for (int q = 0; q < kNumJoints; ++q) {
    if (parent[q] < 0) continue;
    double sum = 0;
    int n = 0;
    for (const Pose3& p : poses) {
      if (!HasJoint(p, q) || !HasJoint(p, parent[q])) continue;
      sum += (p[q] - p[parent[q]]).norm();
      ++n;
    }
    if (n > 0) mu[q] = sum / n;
  }
  return mu;
}

std::vector<double> MeanLengthsFromEndpoints(const std::vector<PersonEndpoints>& people, int root) {
  std::vector<Pose3> poses;
  for (const PersonEndpoints& p : people) {
    poses.push_back(p.first);
    if (p.fixed_last) poses.push_back(p.last);
  }
  return MeanLengthsFromPoses(poses, root);
}

double FacingAngle(const Pose3& pose) {
  if (!HasJoint(pose, kLeftShoulder) || !HasJoint(pose, kRightShoulder)) return 0;
  const Eigen::Vector3d r = pose[kRightShoulder] - pose[kLeftShoulder];
  if (std::hypot(r.x(), r.y()) < 1e-9) return 0;
  return std::atan2(r.y(), r.x());  // rotates the model's +x (the person's right) onto r
}

std::vector<Eigen::Vector3d> RootTrajectory(const Eigen::Vector3d& start, const std::vector<std::vector<Blob>>& blobs,
                                            int num_frames, int root, double theta_m) {
  ORPOSE_CHECK(blobs.size() >= static_cast<size_t>(num_frames) * kNumJoints);
  std::vector<Eigen::Vector3d> traj;
  if (num_frames <= 0) return traj;
  traj.push_back(start);
  for (int t = 1; t < num_frames; ++t) {
    const Blob* b = BestBlobNear(blobs[t * kNumJoints + root], traj.back(), theta_m);
    traj.push_back(b ? b->centroid : traj.back());
  }
  return traj;
}

std::vector<Pose3> InitialTrack(const PersonEndpoints& p, const std::vector<std::vector<Blob>>& blobs, int num_frames,
                                const TrackerOptions& o) {
  ORPOSE_CHECK(num_frames >= 1 && HasAnyJoint(p.first));
  const int root = o.root;
  const std::array<int, kNumJoints> parent = TrackerParents(root), order = TreeOrder(root);
  const std::vector<double> mu = o.mean_length_m.empty() ? DefaultMeanLengths(root) : o.mean_length_m;
  const double facing = FacingAngle(p.first);
  const Eigen::Matrix3d R = Yaw(facing);
  const Pose3 first = FillFromDefault(p.first, facing, root);
  const std::vector<Eigen::Vector3d> traj = RootTrajectory(first[root], blobs, num_frames, root, o.theta_m);
  std::vector<Pose3> track(num_frames);
  track[0] = first;
  for (int t = 1; t < num_frames; ++t) {
    Pose3& x = track[t];
    x[root] = traj[t];
    for (int q : order) {  // §4.2.2, greedy in tree order
      if (q == root) continue;
      const Eigen::Vector3d& at = x[parent[q]];
      const Blob* b = BestBlobNear(blobs[t * kNumJoints + q], at, o.part_neighbourhood * mu[q]);
      x[q] = b ? b->centroid : Eigen::Vector3d(at + R * (kUpright[q] - kUpright[parent[q]]));
    }
  }
  if (num_frames > 1 && p.fixed_last) {
    ORPOSE_CHECK(HasAnyJoint(p.last));
    const double last_facing =
        HasJoint(p.last, kLeftShoulder) && HasJoint(p.last, kRightShoulder) ? FacingAngle(p.last) : facing;
    track[num_frames - 1] = FillFromDefault(p.last, last_facing, root);
  }
  return track;
}

PersonTrack TrackPerson(const PersonEndpoints& p, const std::vector<std::vector<Blob>>& blobs, int num_frames,
                        const TrackerOptions& o, const std::vector<Pose3>* initial) {
  std::string why;
  ORPOSE_CHECK(o.Check(&why));
  ORPOSE_CHECK(num_frames >= 1 && blobs.size() >= static_cast<size_t>(num_frames) * kNumJoints);
  PersonTrack out;
  out.id = p.id;
  out.source = p.source;
  out.fixed_last = p.fixed_last;
  out.initial = initial ? *initial : InitialTrack(p, blobs, num_frames, o);
  ORPOSE_CHECK(out.initial.size() == static_cast<size_t>(num_frames));
  for (const Pose3& x : out.initial)
    for (const Eigen::Vector3d& v : x) ORPOSE_CHECK(v.allFinite());
  out.optimized = out.initial;

  SequenceMrfInput in;
  in.num_parts = kNumJoints;
  in.num_frames = num_frames;
  const std::array<int, kNumJoints> parent = TrackerParents(o.root);
  in.parent.assign(parent.begin(), parent.end());
  in.mean_length = o.mean_length_m.empty() ? DefaultMeanLengths(o.root) : o.mean_length_m;
  in.blobs.assign(blobs.begin(), blobs.begin() + static_cast<size_t>(num_frames) * kNumJoints);
  in.fix_first_last = true;  // §4.2.3.4: the given poses stay
  in.fix_last = p.fixed_last;
  const int free_frames = num_frames - 1 - (p.fixed_last && num_frames > 1 ? 1 : 0);
  if (free_frames <= 0) return out;  // every node is given: nothing to optimise

  TemporalEnergyParams energy = o.energy;
  energy.robust_error = o.robust_error;
  const ScheduleOptions& sc = o.schedule;
  const int n = sc.samples;
  double step = sc.initial_radius_m / n;
  // §4.2.3.4: coarse to fine, s shrinks by `shrink` while n stays; the
  // positions move by each iteration's labels. The 1e-12 absorbs rounding
  // of the repeated products so that a radius equal to the limit still runs.
  for (int it = 1; n * step >= sc.min_radius_m * (1 - 1e-12); ++it, step *= 1 - sc.shrink) {
    const auto t0 = std::chrono::steady_clock::now();
    auto labels = std::make_shared<const DisplacementLabels>(
        sc.sampling == "dense" ? DisplacementLabels::Cube(n, step) : DisplacementLabels::Sparse(n, step));
    int zero = 0;
    while (labels->d[zero] != Eigen::Vector3d::Zero()) ++zero;  // both sets contain d = 0
    in.position.clear();
    for (const Pose3& x : out.optimized) in.position.insert(in.position.end(), x.begin(), x.end());
    const MrfProblem mrf = BuildSequenceMrf(in, energy, labels, PairwiseForm::kDifferenceTable);
    std::vector<int> keep(mrf.num_nodes());
    for (int v = 0; v < mrf.num_nodes(); ++v) keep[v] = mrf.num_labels(v) == 1 ? 0 : zero;
    TrwsSummary summary;
    Solve(o.trws, mrf, &summary);
    ORPOSE_CHECK(summary.IsSolutionUsable());  // finite costs and checked options
    IterationReport r;
    r.iteration = it;
    r.step_m = step;
    r.radius_m = n * step;
    r.labels = labels->size();
    r.energy_zero = mrf.Energy(keep);
    r.lower_bound = summary.lower_bound;
    r.gap = summary.gap;
    r.trws_iterations = summary.iterations;
    r.status = TrwsStatusName(summary.status);
    // Label 0 is in every set, so an iteration never has to raise E: when
    // TRW-S's labelling is worse than keeping the positions, keep them.
    r.accepted = summary.energy <= r.energy_zero;
    r.energy = r.accepted ? summary.energy : r.energy_zero;
    if (r.accepted) {
      for (int t = 0; t < num_frames; ++t) {
        for (int q = 0; q < kNumJoints; ++q) {
          const int v = t * kNumJoints + q;
          if (mrf.num_labels(v) > 1) out.optimized[t][q] += labels->d[summary.labels[v]];
        }
      }
    }
    r.seconds = Seconds(t0);
    out.iterations.push_back(r);
  }
  return out;
}

std::vector<PersonEndpoints> EndpointsFromDetections(const std::vector<std::vector<SkeletonObservation>>& frames,
                                                     double min_score, int max_people, const TrackerOptions& o,
                                                     const BlobOptions& blob_options) {
  std::vector<PersonEndpoints> people;
  if (frames.empty()) return people;
  const int root = o.root;
  auto usable = [&](const SkeletonObservation& s) { return s.score >= min_score && HasJoint(s.room, root); };
  // Frame 0: by score (ties: input order), 3D NMS on the root joint.
  std::vector<int> idx(frames[0].size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return frames[0][a].score > frames[0][b].score; });
  for (int i : idx) {
    const SkeletonObservation& s = frames[0][i];
    if (!usable(s)) continue;
    if (max_people > 0 && static_cast<int>(people.size()) >= max_people) break;
    bool suppressed = false;
    for (const PersonEndpoints& q : people) suppressed = suppressed || (q.first[root] - s.room[root]).norm() <= o.theta_m;
    if (suppressed) continue;
    PersonEndpoints p;
    p.id = static_cast<int>(people.size());
    p.first = s.room;
    p.source = "detection";
    people.push_back(p);
  }
  const int nf = static_cast<int>(frames.size());
  if (nf == 1) {
    for (PersonEndpoints& p : people) p.last = p.first;
    return people;
  }
  // The last frame: the candidate nearest each person's root trajectory end,
  // within θ; persons in score order, each candidate claimed once.
  const std::vector<std::vector<Blob>> blobs = MakeBlobs(frames, blob_options);
  std::vector<bool> claimed(frames[nf - 1].size(), false);
  for (PersonEndpoints& p : people) {
    const Eigen::Vector3d end = RootTrajectory(p.first[root], blobs, nf, root, o.theta_m).back();
    int best = -1;
    double best_d = 0;
    for (size_t i = 0; i < frames[nf - 1].size(); ++i) {
      const SkeletonObservation& s = frames[nf - 1][i];
      if (claimed[i] || !usable(s)) continue;
      const double d = (s.room[root] - end).norm();
      if (d <= o.theta_m && (best < 0 || d < best_d)) best = static_cast<int>(i), best_d = d;
    }
    p.fixed_last = best >= 0;
    if (best >= 0) {
      claimed[best] = true;
      p.last = frames[nf - 1][best].room;
    }
  }
  return people;
}

}  // namespace orpose::temporal
