#include "stages/part_scoring/template_scorer.h"

#include <Eigen/Core>
#include <limits>
#include <map>
#include <mutex>

#include "stages/part_scoring/fft_scorer.h"

#include "stages/pose3dps/model_io.h"
#include "stages/pose3dps/parallel.h"

namespace orpose {
namespace {

ScoreMaps Layout(const Pose3dpsModel& model) {
  ScoreMaps m;
  for (const PartModel& p : model.parts) {
    m.joints.push_back(p.joint);
    m.mixtures.push_back(p.num_mixtures());
  }
  m.cell_size = model.cell_size;
  m.model_hash = ModelHash(model);
  return m;
}

// The template spectra, once per model and plane size: training builds a
// scorer per detected frame (stages/train/mining.cc), and the spectra take
// 80 MB and tens of ms (hundreds where fresh pages are expensive) to
// compute. Keyed by ModelHash (a digest of the whole model, filters
// included); the last one built is kept alive so that frames scored one
// after another share it, the others live as long as a scorer holds them.
std::shared_ptr<const FftCorrelator> CachedCorrelator(const std::string& model_hash, int dims, int plane,
                                                      const std::vector<FftTemplate>& templates) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const FftCorrelator>> cache;
  static std::shared_ptr<const FftCorrelator> last;
  const std::string key = model_hash + "/" + std::to_string(dims) + "/" + std::to_string(plane);
  std::lock_guard<std::mutex> lock(mutex);
  for (auto it = cache.begin(); it != cache.end();) it = it->second.expired() ? cache.erase(it) : std::next(it);
  std::shared_ptr<const FftCorrelator> c = cache[key].lock();
  if (!c) {
    c = std::make_shared<const FftCorrelator>(templates, dims, plane);
    cache[key] = c;
  }
  last = c;
  return c;
}

}  // namespace

const char* ScoringMethodName(ScoringMethod method) { return method == ScoringMethod::kFft ? "fft" : "gemm"; }

bool ParseScoringMethod(const std::string& name, ScoringMethod* method) {
  if (name == "gemm") *method = ScoringMethod::kGemm;
  else if (name == "fft") *method = ScoringMethod::kFft;
  else return false;
  return true;
}

TemplateScorer::~TemplateScorer() = default;

TemplateScorer::TemplateScorer(const Pose3dpsModel& model, ScoringMethod method, int fft_plane)
    : layout_(Layout(model)), dims_(model.feature_dims), method_(method) {
  std::map<std::pair<int, int>, std::vector<std::pair<int, const std::vector<float>*>>> by_size;
  for (int i = 0; i < model.num_parts(); ++i) {
    const PartModel& p = model.parts[i];
    for (int k = 0; k < p.num_mixtures(); ++k) {
      by_size[{p.filter_rows, p.filter_cols}].push_back({layout_.Index(i, k), &p.mixtures[k].filter});
    }
  }
  const int D = dims_;
  for (const auto& [size, templates] : by_size) {
    Group g;
    g.rows = size.first;
    g.cols = size.second;
    const int T = static_cast<int>(templates.size());
    g.weights.assign(static_cast<size_t>(g.rows) * g.cols * D * T, 0.f);
    for (int t = 0; t < T; ++t) {
      g.map_index.push_back(templates[t].first);
      const std::vector<float>& w = *templates[t].second;
      for (int o = 0; o < g.rows * g.cols; ++o) {
        for (int d = 0; d < D; ++d) g.weights[(static_cast<size_t>(o) * D + d) * T + t] = w[static_cast<size_t>(o) * D + d];
      }
    }
    groups_.push_back(std::move(g));
  }
  if (method_ == ScoringMethod::kFft) {
    std::vector<FftTemplate> templates;
    for (int i = 0; i < model.num_parts(); ++i) {
      const PartModel& p = model.parts[i];
      for (int k = 0; k < p.num_mixtures(); ++k)
        templates.push_back({p.filter_rows, p.filter_cols, layout_.Index(i, k), p.mixtures[k].filter.data()});
    }
    fft_ = CachedCorrelator(layout_.model_hash, D, fft_plane, templates);
  }
}

bool TemplateScorer::ScoresByFft(const FeatureLevel& level, const std::vector<CellRect>* rects) const {
  if (!fft_) return false;
  if (!rects) return true;
  const std::vector<CellRect>& rs = *rects;
  const bool whole = rs.size() == 1 && rs[0].row_begin == 0 && rs[0].col_begin == 0 && rs[0].row_end == level.rows() &&
                     rs[0].col_end == level.cols();
  return whole || fft_->Cost(level.rows(), level.cols(), &rs) < GemmCost(rs);
}

double TemplateScorer::GemmCost(const std::vector<CellRect>& rects) const {
  double macs = 0;
  for (const Group& g : groups_) {
    for (const CellRect& b : rects) {
      const int h = b.row_end - b.row_begin, w = b.col_end - b.col_begin;
      if (h > 0 && w > 0) macs += double(h) * (w + g.cols - 1) * g.rows * g.cols * dims_ * g.map_index.size();
    }
  }
  return macs;
}

ScoreLevel TemplateScorer::ScoreLevelFast(const FeatureLevel& level, const std::vector<CellRect>* rects) const {
  using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int H = level.rows(), W = level.cols(), D = dims_;
  ScoreLevel out;
  out.rows = H;
  out.cols = W;
  out.scale = level.scale;
  out.maps.resize(layout_.num_maps());
  const std::vector<CellRect> whole = {{0, H, 0, W}};
  const std::vector<CellRect>& todo = rects ? *rects : whole;
  for (const CellRect& b : todo) {
    ORPOSE_CHECK(0 <= b.row_begin && b.row_begin <= b.row_end && b.row_end <= H);
    ORPOSE_CHECK(0 <= b.col_begin && b.col_begin <= b.col_end && b.col_end <= W);
  }
  std::vector<float> pad;
  for (const Group& g : groups_) {
    const int T = static_cast<int>(g.map_index.size());
    const int top = g.rows / 2, left = g.cols / 2;
    std::vector<cv::Mat> maps(T);
    for (int t = 0; t < T; ++t)
      maps[t] = rects ? cv::Mat(H, W, CV_32FC1, cv::Scalar(-std::numeric_limits<float>::infinity()))
                      : cv::Mat(H, W, CV_32FC1);
    for (const CellRect& b : todo) {
      const int h = b.row_end - b.row_begin, w = b.col_end - b.col_begin;
      if (h == 0 || w == 0) continue;
      // The rectangle's cells and the template support around them, zero
      // outside the level, plus g.cols spare cells for the last offsets'
      // blocks: block cell (y, x) is level cell (row_begin - top + y, col_begin - left + x).
      const int Wp = w + g.cols - 1, Hp = h + g.rows - 1;
      pad.assign((static_cast<size_t>(Hp) * Wp + g.cols) * D, 0.f);
      const int c0 = std::max(0, b.col_begin - left), c1 = std::min(W, b.col_begin - left + Wp);
      for (int y = 0; y < Hp; ++y) {
        const int r = b.row_begin - top + y;
        if (r < 0 || r >= H || c0 >= c1) continue;
        std::copy(level.cell(r, c0), level.cell(r, c0) + static_cast<size_t>(c1 - c0) * D,
                  pad.data() + (static_cast<size_t>(y) * Wp + (c0 - (b.col_begin - left))) * D);
      }
      RowMat acc = RowMat::Zero(static_cast<Eigen::Index>(h) * Wp, T);
      for (int dr = 0; dr < g.rows; ++dr) {
        for (int dc = 0; dc < g.cols; ++dc) {
          const int o = dr * g.cols + dc;
          Eigen::Map<const RowMat> F(pad.data() + (static_cast<size_t>(dr) * Wp + dc) * D,
                                     static_cast<Eigen::Index>(h) * Wp, D);
          Eigen::Map<const RowMat> Wt(g.weights.data() + static_cast<size_t>(o) * D * T, D, T);
          acc.noalias() += F * Wt;
        }
      }
      for (int t = 0; t < T; ++t) {
        for (int y = 0; y < h; ++y) {
          float* row = maps[t].ptr<float>(b.row_begin + y) + b.col_begin;
          for (int x = 0; x < w; ++x) row[x] = acc(static_cast<Eigen::Index>(y) * Wp + x, t);
        }
      }
    }
    for (int t = 0; t < T; ++t) out.maps[g.map_index[t]] = maps[t];
  }
  return out;
}

ScoreMaps TemplateScorer::Score(const FeaturePyramid& pyramid, int threads,
                                const std::vector<std::vector<CellRect>>* rects) const {
  ORPOSE_CHECK(pyramid.feature_dims == dims_);
  ORPOSE_CHECK(!rects || rects->size() == pyramid.levels.size());
  ScoreMaps out = layout_;
  const int L = static_cast<int>(pyramid.levels.size());
  out.levels.resize(L);
  std::vector<int> gemm, fft;
  for (int l = 0; l < L; ++l) (ScoresByFft(pyramid.levels[l], rects ? &(*rects)[l] : nullptr) ? fft : gemm).push_back(l);
  ParallelFor(static_cast<int>(gemm.size()), threads, [&](int b, int e) {
    for (int i = b; i < e; ++i) {
      const int l = gemm[i];
      out.levels[l] = ScoreLevelFast(pyramid.levels[l], rects ? &(*rects)[l] : nullptr);
    }
  });
  if (fft.empty()) return out;
  for (int l : fft) {
    ScoreLevel& sl = out.levels[l];
    const FeatureLevel& level = pyramid.levels[l];
    sl.rows = level.rows();
    sl.cols = level.cols();
    sl.scale = level.scale;
    sl.maps.resize(layout_.num_maps());
    for (cv::Mat& m : sl.maps) m.create(sl.rows, sl.cols, CV_32FC1);
  }
  fft_->Score(pyramid, fft, threads, &out.levels, rects);
  if (!rects) return out;
  // The Score contract with rectangles: only their cells are scored.
  for (int l : fft) {
    ScoreLevel& sl = out.levels[l];
    cv::Mat in(sl.rows, sl.cols, CV_8U, cv::Scalar(0));
    for (const CellRect& b : (*rects)[l]) {
      ORPOSE_CHECK(0 <= b.row_begin && b.row_begin <= b.row_end && b.row_end <= sl.rows);
      ORPOSE_CHECK(0 <= b.col_begin && b.col_begin <= b.col_end && b.col_end <= sl.cols);
      in(cv::Range(b.row_begin, b.row_end), cv::Range(b.col_begin, b.col_end)).setTo(1);
    }
    for (cv::Mat& m : sl.maps) m.setTo(-std::numeric_limits<float>::infinity(), in == 0);
  }
  return out;
}

ScoreMaps ScoreNaive(const Pose3dpsModel& model, const FeaturePyramid& pyramid) {
  ScoreMaps out = Layout(model);
  const int D = model.feature_dims;
  for (const FeatureLevel& level : pyramid.levels) {
    ScoreLevel sl;
    sl.rows = level.rows();
    sl.cols = level.cols();
    sl.scale = level.scale;
    for (const PartModel& p : model.parts) {
      for (const MixtureModel& mx : p.mixtures) {
        cv::Mat m(sl.rows, sl.cols, CV_32FC1);
        for (int r = 0; r < sl.rows; ++r) {
          for (int c = 0; c < sl.cols; ++c) {
            double s = 0;
            for (int dr = 0; dr < p.filter_rows; ++dr) {
              for (int dc = 0; dc < p.filter_cols; ++dc) {
                const int rr = r - p.filter_rows / 2 + dr, cc = c - p.filter_cols / 2 + dc;
                if (rr < 0 || cc < 0 || rr >= sl.rows || cc >= sl.cols) continue;
                const float* f = level.cell(rr, cc);
                const float* w = mx.filter.data() + (static_cast<size_t>(dr) * p.filter_cols + dc) * D;
                for (int d = 0; d < D; ++d) s += double(w[d]) * f[d];
              }
            }
            m.at<float>(r, c) = static_cast<float>(s);
          }
        }
        sl.maps.push_back(m);
      }
    }
    out.levels.push_back(std::move(sl));
  }
  return out;
}

}  // namespace orpose
