#include "stages/rf_prior/prior_forest.h"

#include <algorithm>
#include <map>

namespace orpose::rfprior {
namespace {

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Rows `rows` of `base` with the context column `context` appended when
// `layer` >= 2.
cv::Mat LayerInput(const cv::Mat& base, const std::vector<double>* context, int layer) {
  if (layer <= 1) return base;
  cv::Mat x(base.rows, kNumBaseFeatures + 1, CV_32F);
  base.copyTo(x.colRange(0, kNumBaseFeatures));
  for (int i = 0; i < base.rows; ++i) x.at<float>(i, kContextIndex) = static_cast<float>((*context)[i]);
  return x;
}

cv::Mat SelectRows(const cv::Mat& m, const std::vector<int>& rows) {
  cv::Mat out(static_cast<int>(rows.size()), m.cols, m.type());
  for (size_t i = 0; i < rows.size(); ++i) m.row(rows[i]).copyTo(out.row(static_cast<int>(i)));
  return out;
}

Status GrowForest(const cv::Mat& x, const std::vector<int>& labels, const std::vector<int>& rows,
                  const ForestParams& p, uint64_t seed, Forest* out) {
  cv::Mat xs = rows.empty() ? x : SelectRows(x, rows);
  cv::Mat y(xs.rows, 1, CV_32F);
  int pos = 0;
  for (int i = 0; i < xs.rows; ++i) {
    const int l = labels[rows.empty() ? i : rows[i]];
    y.at<float>(i) = static_cast<float>(l);
    pos += l;
  }
  if (pos == 0 || pos == xs.rows) {
    return Status::Error("the training set has " + std::to_string(pos) + " valid and " +
                         std::to_string(xs.rows - pos) + " spurious skeletons: a forest needs both");
  }
  Forest rt = cv::ml::RTrees::create();
  rt->setMaxDepth(p.max_depth);
  rt->setMinSampleCount(p.min_sample_count);
  rt->setRegressionAccuracy(0);
  rt->setUseSurrogates(false);
  rt->setMaxCategories(2);
  rt->setCVFolds(0);
  rt->setUse1SERule(false);
  rt->setTruncatePrunedTree(false);
  rt->setPriors(cv::Mat());
  rt->setCalculateVarImportance(false);
  rt->setActiveVarCount(p.active_vars);
  rt->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, p.trees, 0));
  // Float responses: ordered, so these are regression trees (see the header).
  cv::Ptr<cv::ml::TrainData> td = cv::ml::TrainData::create(xs, cv::ml::ROW_SAMPLE, y);
  cv::theRNG() = cv::RNG(seed);
  try {
    if (!rt->train(td)) return Status::Error("OpenCV RTrees::train failed");
  } catch (const cv::Exception& e) {
    return Status::Error(std::string("OpenCV RTrees::train: ") + e.what());
  }
  *out = rt;
  return Status::Ok();
}

// Fold of every sample: the sorted distinct blocks cut into `folds`
// contiguous runs of (nearly) equal length.
std::vector<int> FoldOf(const std::vector<int>& blocks, int folds) {
  std::vector<int> distinct = blocks;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::map<int, int> fold_of_block;
  const int n = static_cast<int>(distinct.size());
  for (int i = 0; i < n; ++i) fold_of_block[distinct[i]] = static_cast<int>(static_cast<int64_t>(i) * folds / n);
  std::vector<int> out;
  out.reserve(blocks.size());
  for (int b : blocks) out.push_back(fold_of_block[b]);
  return out;
}

}  // namespace

int PriorTrainingData::positives() const {
  int n = 0;
  for (int l : labels) n += l;
  return n;
}

void AppendSample(const PriorSkeleton& s, bool valid, int block, PriorTrainingData* d) {
  cv::Mat row(1, kNumBaseFeatures, CV_32F);
  BaseFeatures(s, row.ptr<float>(0));
  d->features.push_back(row);
  d->labels.push_back(valid ? 1 : 0);
  d->blocks.push_back(block);
}

uint64_t ForestSeed(int seed, int layer, int fold) {
  uint64_t h = SplitMix64(static_cast<uint64_t>(seed));
  h = SplitMix64(h ^ static_cast<uint64_t>(layer));
  h = SplitMix64(h ^ static_cast<uint64_t>(fold + 1));
  return h ? h : 1;
}

std::vector<double> PredictForest(const Forest& forest, const cv::Mat& x) {
  ORPOSE_CHECK(x.type() == CV_32F && x.cols == forest->getVarCount());
  std::vector<double> out(x.rows, 0.0);
  if (x.rows == 0) return out;
  cv::Mat votes;
  forest->getVotes(x, votes, cv::ml::StatModel::Flags(cv::ml::DTrees::PREDICT_SUM));
  ORPOSE_CHECK(votes.rows == x.rows && votes.type() == CV_32F);
  for (int i = 0; i < x.rows; ++i) {
    const float* v = votes.ptr<float>(i);
    double sum = 0;
    for (int t = 0; t < votes.cols; ++t) sum += v[t];
    out[i] = sum / votes.cols;
  }
  return out;
}

Status TrainAutoContext(const PriorTrainingData& data, const ForestParams& forest, const AutoContextParams& ac,
                        std::vector<Forest>* layers, std::vector<std::vector<double>>* train_confidence) {
  ORPOSE_CHECK(data.features.rows == data.size() && static_cast<int>(data.blocks.size()) == data.size());
  const bool oof = ac.context == "out_of_fold";
  std::vector<int> fold;
  int folds = 0;
  if (oof && ac.layers > 1) {
    fold = FoldOf(data.blocks, ac.folds);
    folds = *std::max_element(fold.begin(), fold.end()) + 1;
    if (folds < 2) return Status::Error("out_of_fold context needs samples from at least 2 frames");
  }
  layers->clear();
  if (train_confidence) train_confidence->assign(data.size(), {});
  std::vector<double> context;  // the previous layer's P(valid) per training sample
  for (int layer = 1; layer <= ac.layers; ++layer) {
    const cv::Mat x = LayerInput(data.features, &context, layer);
    Forest f;
    Status st = GrowForest(x, data.labels, {}, forest, ForestSeed(ac.seed, layer, -1), &f);
    if (!st.ok()) return st.Prepend("layer " + std::to_string(layer));
    layers->push_back(f);
    std::vector<double> next;
    if (oof && layer < ac.layers) {
      next.assign(data.size(), 0.0);
      for (int k = 0; k < folds; ++k) {
        std::vector<int> train_rows, test_rows;
        for (int i = 0; i < data.size(); ++i) (fold[i] == k ? test_rows : train_rows).push_back(i);
        Forest fk;
        st = GrowForest(x, data.labels, train_rows, forest, ForestSeed(ac.seed, layer, k), &fk);
        if (!st.ok()) return st.Prepend("layer " + std::to_string(layer) + ", fold " + std::to_string(k + 1));
        const std::vector<double> p = PredictForest(fk, SelectRows(x, test_rows));
        for (size_t i = 0; i < test_rows.size(); ++i) next[test_rows[i]] = p[i];
      }
    } else {
      next = PredictForest(f, x);
    }
    if (train_confidence) {
      for (int i = 0; i < data.size(); ++i) (*train_confidence)[i].push_back(next[i]);
    }
    context = std::move(next);
  }
  return Status::Ok();
}

std::vector<std::vector<double>> PredictLayers(const std::vector<Forest>& layers, const cv::Mat& base) {
  std::vector<std::vector<double>> out(base.rows);
  std::vector<double> context;
  for (size_t k = 0; k < layers.size(); ++k) {
    const int layer = static_cast<int>(k) + 1;
    context = PredictForest(layers[k], LayerInput(base, &context, layer));
    for (int i = 0; i < base.rows; ++i) out[i].push_back(context[i]);
  }
  return out;
}

std::vector<double> PredictSkeleton(const std::vector<Forest>& layers, const PriorSkeleton& s) {
  cv::Mat row(1, kNumBaseFeatures, CV_32F);
  BaseFeatures(s, row.ptr<float>(0));
  return PredictLayers(layers, row)[0];
}

}  // namespace orpose::rfprior
