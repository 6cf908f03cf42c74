// `orpose train parts`: learning a 3DPS model as Yang & Ramanan 2013 do
// (§5.2.5: "all parameters are learned using the same approach"):
//
//  0. data: positives (training_data.h, + left/right flips) and random
//     negative windows from frames without people, prepared once and cached
//     in the workdir (keyed by the data and every option that shapes them);
//  1. mixtures by k-means (mixtures.h); the parts alone: each joint's K
//     templates and biases as one linear SVM against the random windows;
//  2. the full model with the mixtures fixed: rounds of hard-negative mining
//     (mining.h) over frames without people and regions of frames with
//     people away from them, then the QP over positives + the negative cache;
//  3. latent mixtures: rounds of relabelling each positive's mixtures to the
//     model's best at its annotated positions (examples.h), mining, QP.
// Mining keeps the best `negatives_per_frame` configurations of every mined
// frame even when they already score below -1 (FMP keeps only those above
// -1): each round's QP starts from alpha = 0 over the cache, and a cache
// without the configurations the previous model already pushed down lets
// the QP fall back to the smallest w that lifts the positives, i.e. undo the
// previous round (seen on the first joint round, whose parts-alone model
// scores every background configuration far below -1).
// Mining also suppresses near-duplicates (NMS at 0.8 overlap, `mining_nms`)
// and keeps 100 per frame: the best configurations without suppression are
// a hundred variants of one hot spot, and a round then fixes one spot per
// frame (on a 14-frame synthetic set: training-frame PCK 3 % at overlap 0.5,
// 49 % at 0.8, with 3 + 2 rounds).
// The QP (dual_qp.h) reports its duality gap per pass; the negative cache is
// capped (cache_mb) by dropping easy negatives (alpha 0, score < -1), FMP's
// shrinking.
//
// Resumable and deterministic: after every step the model, the labels and
// the negative cache are written to the workdir (atomically); a rerun picks
// up after the last completed step. Each QP starts from alpha = 0 (FMP warm
// starts): the state after a step then fully determines the rest, so a
// resumed run gives the same bytes as an uninterrupted one; mining runs
// frames in parallel and merges them in frame order, so `threads` does not
// change results either. The QP is a small part of the time (mining
// dominates).
//
// Output: the model JSON (model_io.h), `<output>.train.json` beside it (the
// options, times per step, peak memory, QP reports, counts) and, with
// held-out recordings, `<output>.eval.json` (PCK as the thesis, VOC AP
// normal and normal + difficult) with COCO results `<output>.results.json`.
#pragma once

#include <string>

#include "io/status.h"
#include "stages/train/train_options.h"

namespace orpose::train {

struct TrainSummary {
  int positives = 0, negatives = 0;
  double seconds = 0;
  double peak_rss_mb = 0;
};

Status TrainParts(const TrainPartsOptions& options, TrainSummary* summary = nullptr);

}  // namespace orpose::train
