// The temporal tracker of thesis chapter 4 for one person over a whole
// sequence: §4.2.1 root trajectory, §4.2.2 greedy part initialisation with
// a default upright model, and the §4.2.3.4 coarse-to-fine optimisation of
// the MRF of eq. 4.1 (sequence_mrf.h) by TRW-S (trws.h; the thesis uses
// fast-PD, see trws.h for why not).
//
// Kinematic tree: MVOR's ten joints rooted at the neck (kParent = {1, -1, 1,
// 1, 1, 1, 2, 3, 6, 7}: head, shoulders and hips hang off the neck, elbows
// off shoulders, wrists off elbows). The thesis roots its 17-keypoint tree
// at the left chest, which MVOR lacks; the neck is the trunk joint.
//
// Room frame: z up, floor z = 0 (io/calibration). The default model is a
// person standing upright, arms by the side, facing +y in its own frame
// (x = the person's right); it is rotated about z to the facing the first
// pose's shoulders give, so "left" stays the person's left.
#pragma once

#include <string>
#include <vector>

#include "io/joints.h"
#include "io/options.h"
#include "stages/temporal/blobs.h"
#include "stages/temporal/sequence_mrf.h"
#include "stages/temporal/trws.h"

namespace orpose::temporal {

// The given poses of a person (§4.2: "provided manually", or from detections).
struct PersonEndpoints {
  int id = 0;
  Pose3 first = MissingPose();  // frame 0
  Pose3 last = MissingPose();   // the last frame (used when fixed_last)
  bool fixed_last = true;       // the last frame is kept at `last` during the optimisation
  std::string source;           // "annotation" | "detection"
};

struct ScheduleOptions {  // §4.2.3.4 / §4.3.1
  std::string sampling = "dense";  // dense L(n,s) cube | sparse (7 directions)
  int samples = 1;                 // n; thesis picks dense L(1, 0.6)
  double initial_radius_m = 0.6;   // initial step s0 = initial_radius_m / n
  double shrink = 0.2;             // s <- (1 - shrink) s per iteration
  double min_radius_m = 0.05;      // stop once n * s < this

  void Describe(OptionsDescriber& d);
  bool Check(std::string* why) const;
};

struct TrackerOptions {
  double theta_m = 0.4;    // §4.2.1 trajectory sphere θ (thesis: 0.4, the trunk radius)
  // §4.2.2 neighbourhood of a part around its parent: this × μ. The thesis
  // says "the average part size"; a scale of exactly 1 would cut off about
  // half of the correct detections, whose distance to the parent scatters
  // around μ, hence the margin.
  double part_neighbourhood = 1.25;
  int root = kNeck;        // root of the kinematic tree (the thesis's left chest has no MVOR joint; the neck is the trunk joint)
  bool robust_error = true;  // M(x) of eq. 4.3; false: the plain weighted distance C (Fig. 4.6 "without ROEF");
                             // TrackPerson copies it into energy.robust_error
  TemporalEnergyParams energy;
  ScheduleOptions schedule;
  TrwsOptions trws;
  std::vector<double> mean_length_m;  // μ per part to its parent; empty = DefaultMeanLengths (MVOR's means)

  bool Check(std::string* why) const;  // schedule, energy, trws, root, mean_length_m size
};

// The kinematic tree rooted at `root` (kParent re-rooted; parent -1 for the
// root), the parts in breadth-first order from the root, and the built-in μ
// per part to its parent in that tree (the upright model's part lengths).
std::array<int, kNumJoints> TrackerParents(int root = kNeck);
std::array<int, kNumJoints> TreeOrder(int root = kNeck);
std::vector<double> DefaultMeanLengths(int root = kNeck);
// The upright default model, offsets from the neck in the person's frame
// (x right, y forward, z up), metres.
const std::array<Eigen::Vector3d, kNumJoints>& DefaultUprightOffsets();

// μ of eq. 4.5 measured on given poses: per part, the mean distance to its
// parent over the poses that have both (DefaultMeanLengths where none has).
// From the endpoints: the given first and (fixed) last poses of every person
// of the sequence, the sequence's own average kinematic model (§4.2.3.2:
// lengths "do not vary much across persons", so one model serves all).
std::vector<double> MeanLengthsFromPoses(const std::vector<Pose3>& poses, int root = kNeck);
std::vector<double> MeanLengthsFromEndpoints(const std::vector<PersonEndpoints>& people, int root = kNeck);

// The person's facing as a rotation angle about z: the default model's
// +x (person's right) maps to the direction left_shoulder -> right_shoulder
// of `pose`; 0 when a shoulder is missing.
double FacingAngle(const Pose3& pose);

struct IterationReport {
  int iteration = 0;        // 1-based
  double step_m = 0;        // s
  double radius_m = 0;      // n · s
  int labels = 0;           // |L(n, s)|
  double energy = 0;        // E of TRW-S's labelling
  double energy_zero = 0;   // E of label 0 (keeping the previous positions): energy <= energy_zero
  double lower_bound = 0;
  double gap = 0;
  int trws_iterations = 0;
  std::string status;       // TrwsStatusName
  bool accepted = true;     // false: TRW-S's labelling was worse than label 0, positions kept
  double seconds = 0;       // wall time of this iteration (build + solve)
};

struct PersonTrack {
  int id = 0;
  std::string source;
  bool fixed_last = true;
  std::vector<Pose3> initial, optimized;  // [frame]
  std::vector<IterationReport> iterations;
};

// §4.2.1: from `start` (frame 0), per frame the root blob of highest
// confidence within θ of the previous position (ties: the nearer, then the
// first), else the previous position carried over.
std::vector<Eigen::Vector3d> RootTrajectory(const Eigen::Vector3d& start, const std::vector<std::vector<Blob>>& blobs,
                                            int num_frames, int root, double theta_m);

// §4.2.1 root trajectory + §4.2.2 greedy part initialisation, frames [0, num_frames).
std::vector<Pose3> InitialTrack(const PersonEndpoints& p, const std::vector<std::vector<Blob>>& blobs, int num_frames,
                                const TrackerOptions& o);

// The coarse-to-fine MRF optimisation over the whole sequence (first frame
// fixed; last frame fixed when p.fixed_last). `initial` overrides
// InitialTrack (e.g. the noisy initialisation of Table 4.2); it must have
// num_frames finite poses. Options must pass Check (checked).
PersonTrack TrackPerson(const PersonEndpoints& p, const std::vector<std::vector<Blob>>& blobs, int num_frames,
                        const TrackerOptions& o, const std::vector<Pose3>* initial = nullptr);

// Endpoints from the sequence's most confident detections (no annotation
// file): people of frame 0 = candidates by score, 3D NMS on the neck
// (theta_m), score >= min_score, at most max_people (0 = no limit); last pose
// = the last frame's candidate whose neck is nearest the person's initial
// root trajectory end (InitialTrack over the neck blobs), within theta_m,
// else fixed_last = false. A candidate without a neck is skipped. Ids 0, 1, ...
std::vector<PersonEndpoints> EndpointsFromDetections(const std::vector<std::vector<SkeletonObservation>>& frames,
                                                     double min_score, int max_people, const TrackerOptions& o,
                                                     const BlobOptions& blob_options = {});

}  // namespace orpose::temporal
