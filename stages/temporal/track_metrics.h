// The accuracy measures of thesis §4.3: the 3D Euclidean distance between a
// tracked part and its ground-truth position, as mean ± standard deviation
// over frames (Fig. 4.5, Table 4.2) or per part (Fig. 4.6), and the
// detector's misdetection rate of Table 4.1 ("the ratio of parts in the
// ground-truth skeletons, for all persons and in the complete sequence,
// that cannot be associated with any part detection").
//
// Frames whose pose was given and kept fixed (the first, and the last when
// fixed) are left out of the errors: they are ground truth by construction,
// so counting them would flatter short sequences.
#pragma once

#include <array>
#include <vector>

#include "io/joints.h"
#include "stages/temporal/blobs.h"
#include "stages/temporal/sequence_mrf.h"
#include "stages/temporal/sequence_truth.h"

namespace orpose::temporal {

struct MeanStd {
  double mean = 0, std = 0;  // population std
  int64_t n = 0;
};
MeanStd Summarise(const std::vector<double>& values);

// Distances in metres, per part.
struct PartErrors {
  std::array<std::vector<double>, kNumJoints> part;
  std::vector<double> All() const;
  void Append(const PartErrors& other);
};

// The errors of `track` ([group]) against person `person_id` of `truth`, over
// groups [first, last] minus the fixed ones; `parts` selects the joints
// (empty = all). A group where the person or the joint is unannotated, or
// the track's joint is missing, is skipped.
PartErrors TrackErrors(const std::vector<Pose3>& track, const SequenceTruth& truth, int person_id,
                       bool fixed_first, bool fixed_last, const std::vector<int>& parts = {});

// Per part and overall: the fraction of annotated (group, person, part)
// whose part has no blob within `distance_m` (Table 4.1's "BPD misdetection").
struct Misdetection {
  std::array<double, kNumJoints> part{};
  double all = 0;
};
Misdetection MisdetectionRates(const std::vector<std::vector<Blob>>& blobs, const SequenceTruth& truth,
                               double distance_m);

}  // namespace orpose::temporal
