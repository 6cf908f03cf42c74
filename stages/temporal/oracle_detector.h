// A stand-in for the thesis's body part detector in the chapter-4
// experiments, and only there (never a stage): the random-forest BPD of
// [Buys 2013] that §4.2.1 clusters into blobs is not available here (PCL's
// trained forest is not in Debian), and our own per-frame detector (3DPS
// candidates, blobs.h) is much weaker than it on the synthetic data. To
// reproduce the conditions of §4.3 (BPD misdetection 27-47 %, Table 4.1),
// the experiments can also take blobs from an "oracle" classifier that sees
// the rendered depth:
//  - a part is seen in a view when the depth measured around the ground-truth
//    joint's pixel (median of the valid readings in a (2w+1)² window) lies
//    within surface_tolerance_m of the joint's own depth: the BPD labels
//    surface pixels, so a part hidden behind the table, a drape or another
//    person gives no blob, while a part seen on its own surface does;
//  - the blob's centroid is that surface point back-projected (so it carries
//    the sensor's noise and sits on the surface, in front of the joint
//    centre, as a cluster of labelled pixels does), plus centroid_sigma_m;
//  - a seen part is still missed with probability miss_rate (the forest's
//    own failures), and each frame gets Poisson(clutter_per_frame)
//    mislabelled blobs: a random person's random joint surface labelled as
//    another part, with a low vote (the BPD's frequent small wrong blobs);
//  - a blob's vote is uniform in [0.5, 1] (a pixel count proxy), clutter's
//    in [0.05, 0.4]; confidences are normalised per part and frame as in
//    §4.2.1 (largest = 1).
// Deterministic: one random stream per frame from (seed, frame).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/options.h"
#include "io/recording.h"
#include "io/status.h"
#include "stages/temporal/sequence_mrf.h"
#include "stages/temporal/sequence_truth.h"

namespace orpose::temporal {

struct OracleDetectorOptions {
  double surface_tolerance_m = 0.15;  // |measured − joint depth| for a part to count as seen
  int window_px = 2;                  // w of the (2w+1)² median window
  double miss_rate = 0.15;            // misdetection of a seen part
  double centroid_sigma_m = 0.02;     // jitter of a blob's centroid
  double clutter_per_frame = 2;       // mean number of mislabelled blobs per frame
  int64_t seed = 1;

  void Describe(OptionsDescriber& d);
};

struct OracleStats {
  int64_t parts = 0;       // annotated (frame, person, joint) triples
  int64_t seen = 0;        // seen in at least one view
  int64_t blobs = 0;       // blobs made (clutter included)
  int64_t clutter = 0;
};

// blobs[group * kNumJoints + part] over the recording's groups. A depth
// frame that cannot be read is an error naming the file.
Status OracleBlobs(const SequenceTruth& truth, const Recording& recording, const OracleDetectorOptions& o,
                   std::vector<std::vector<Blob>>* blobs, OracleStats* stats = nullptr);

// Conf of every blob divided by the largest of its part and frame (§4.2.1).
void NormaliseBlobConfidences(std::vector<std::vector<Blob>>* blobs);

}  // namespace orpose::temporal
