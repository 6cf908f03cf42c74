// The random-forest prior of §6.2.3: layers of OpenCV random forests
// (cv::ml::RTrees) in an auto-context scheme.
//
// Each forest is an ensemble of binary trees whose leaves hold the fraction
// of valid skeletons among the training samples that reached them: the trees
// are regression trees on 0/1 labels (their squared-error split criterion is
// the Gini impurity of the two classes up to a factor 2, so the splits are
// those of Gini classification trees), and P(valid) is "the mean over all
// predictions" of the trees (§6.2.3), read tree by tree (RTrees::getVotes with
// PREDICT_SUM) and averaged here in a fixed order. Trees are grown on
// bootstrap samples with sqrt(#features) candidate variables per split
// (Breiman's defaults, RTrees' own), exactly `trees` of them (the OOB-error
// stopping rule is off).
//
// Auto-context (Tu & Bai 2010; §6.2.3 "a multi-layer scheme"): layer 1 sees
// the base features (prior_features.h); layer k >= 2 also sees layer k-1's
// P(valid) of the same skeleton. The confidences layer k is trained on are
// either the previous layer's predictions on its own training set
// ("in_sample", the textbook scheme — the thesis does not say otherwise) or
// out-of-fold predictions ("out_of_fold": `folds` forests each trained
// without one contiguous block of frames, so a layer learns how far the
// previous layer's confidence can be trusted on unseen data).
//
// Determinism: RTrees draws its bootstraps and candidate variables from
// cv::theRNG() (OpenCV 4.6 rtrees.cpp), which is reset from the seed, the
// layer and the fold before every forest is grown, and OpenCV grows a forest
// in the calling thread: the same samples and parameters give the same
// forests, and the same model file bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "io/options.h"
#include "io/status.h"
#include "stages/rf_prior/prior_features.h"

namespace orpose::rfprior {

struct ForestParams {
  int trees = 100;            // §6.3.2: "100 shallow trees"
  int max_depth = 10;         // §6.3.2: "a maximum depth of 10"
  int min_sample_count = 5;   // a node with fewer training samples is not split
  int active_vars = 0;        // candidate variables per split; 0 = sqrt(#features)

  void Describe(OptionsDescriber& d) {
    d.Field("trees", &trees, "trees per forest (§6.3.2: 100)").Range(1, 10000);
    d.Field("max_depth", &max_depth, "maximum tree depth (§6.3.2: 10)").Range(1, 25);
    d.Field("min_sample_count", &min_sample_count, "nodes with fewer training samples become leaves").Range(1, 100000);
    d.Field("active_vars", &active_vars, "candidate variables per split; 0 = sqrt(number of features)")
        .Range(0, kNumBaseFeatures + 1);
  }
};

struct AutoContextParams {
  int layers = 4;                        // §6.3.2: the fourth layer is used
  std::string context = "in_sample";     // in_sample | out_of_fold (see the header)
  int folds = 5;                         // out_of_fold: blocks of frames
  int seed = 1;                          // of every forest's bootstraps and splits

  void Describe(OptionsDescriber& d) {
    d.Field("layers", &layers, "auto-context layers (§6.2.3; the thesis uses the 4th)").Range(1, 20);
    d.Field("context", &context,
            "what layer k is trained on as layer k-1's confidence: in_sample (its predictions on the training "
            "set) or out_of_fold (predictions of forests that did not see the sample's block of frames)")
        .OneOf({"in_sample", "out_of_fold"});
    d.Field("folds", &folds, "out_of_fold: contiguous blocks of frames").Range(2, 100);
    d.Field("seed", &seed, "random seed of the forests (bootstraps, split variables)").Range(0, 2147483647);
  }
};

// Training samples: base features, labels and the block (frame ordinal)
// each sample comes from; a flipped copy shares its original's block.
struct PriorTrainingData {
  cv::Mat features;          // N x kNumBaseFeatures, CV_32F
  std::vector<int> labels;   // 1 valid, 0 spurious
  std::vector<int> blocks;   // ordinal of the sample's frame (any increasing order)
  int size() const { return static_cast<int>(labels.size()); }
  int positives() const;
};

void AppendSample(const PriorSkeleton& s, bool valid, int block, PriorTrainingData* data);

using Forest = cv::Ptr<cv::ml::RTrees>;

// Grows the auto-context layers. Fails (a message, no throw) when the data
// has no positive or no negative sample. `train_confidence`, if given,
// receives P(valid) of every training sample per layer (what the next layer
// was trained on: in-sample or out-of-fold).
Status TrainAutoContext(const PriorTrainingData& data, const ForestParams& forest, const AutoContextParams& ac,
                        std::vector<Forest>* layers, std::vector<std::vector<double>>* train_confidence = nullptr);

// P(valid) of one forest for each row of `x` (N x NumFeatures(layer)).
std::vector<double> PredictForest(const Forest& forest, const cv::Mat& x);

// P(valid) of every layer for each row of `base` (N x kNumBaseFeatures):
// result[i][k] is layer k+1's output for sample i.
std::vector<std::vector<double>> PredictLayers(const std::vector<Forest>& layers, const cv::Mat& base);

// The same for one skeleton.
std::vector<double> PredictSkeleton(const std::vector<Forest>& layers, const PriorSkeleton& s);

// The seed of layer `layer` (1-based), fold `fold` (-1 = the final forest).
uint64_t ForestSeed(int seed, int layer, int fold);

}  // namespace orpose::rfprior
