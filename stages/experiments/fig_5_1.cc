#include "stages/experiments/fig_5_1.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "datasets/generator.h"
#include "datasets/staging.h"
#include "io/atomic_file.h"
#include "io/joints.h"
#include "stages/depth_decode/depth_convert.h"
#include "stages/depth_decode/depth_decode.h"
#include "stages/depth_decode/median_filter.h"
#include "stages/eval/pck.h"
#include "stages/train/mining.h"
#include "stages/train/mixtures.h"
#include "stages/train/training_data.h"

namespace orpose::experiments {
namespace {

using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Person ids in the staged frames.
enum : int { kFrontId = 1, kBackId = 2, kTemplateId = 3 };
// Seed purposes (datasets/random.h SeedOf), so streams never collide.
enum : uint64_t { kSeedShape = 11, kSeedPose = 12 };

Eigen::Isometry3d LookAt(const V3& pos, const V3& target) {  // as the generator's rig (z forward, y down)
  const V3 z = (target - pos).normalized();
  const V3 x = z.cross(V3::UnitZ()).normalized();
  const V3 y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << x, y, z;
  T.translation() = pos;
  return T;
}

// The geometry every frame shares: the camera and the floor directions.
struct Layout {
  V2 camera, forward, side;  // side: forward turned 90 degrees counter-clockwise
  V2 At(double along, double across) const { return camera + along * forward + across * side; }
};

Layout MakeLayout(const Fig51Options& o) {
  Layout l;
  l.camera = V2(o.camera_xy[0], o.camera_xy[1]);
  l.forward = (V2(o.aim_xy[0], o.aim_xy[1]) - l.camera).normalized();
  l.side = V2(-l.forward.y(), l.forward.x());
  return l;
}

// A standing person facing the camera with seeded variation: one of the
// activities whose arms stay at or in front of the body (stand, hands
// together, reach), drawn like the shape from (seed, configuration, id), so
// a configuration renders the same whatever else is in the grid.
synth::StagedPerson MakePerson(int id, const V2& root, const V2& camera, int64_t seed, int frame) {
  const uint64_t config = static_cast<uint64_t>(frame);
  synth::Rng shape_rng(synth::SeedOf({static_cast<uint64_t>(seed), kSeedShape, config, static_cast<uint64_t>(id)}));
  synth::Rng pose_rng(synth::SeedOf({static_cast<uint64_t>(seed), kSeedPose, config, static_cast<uint64_t>(id)}));
  static const synth::Activity kActivities[3] = {synth::Activity::kStand, synth::Activity::kHandsTogether,
                                                 synth::Activity::kReach};
  synth::StagedPerson p;
  p.id = id;
  p.shape = synth::RandomBodyShape(&shape_rng, 0.0);
  const double yaw = synth::YawTowards(root, camera) + pose_rng.Uniform(-0.25, 0.25);
  p.pose = synth::ActivityPose(kActivities[pose_rng.Int(0, 2)], root, yaw, &pose_rng);
  return p;
}

// The frame number and seed stream of a (gap, offset) configuration, from
// its millimetres (0 is the template frame; Check bounds both).
int ConfigKey(double gap_m, double offset_m, int variant) {
  return 1 + variant * 50000000 + static_cast<int>(std::lround(gap_m * 1000)) * 10000 +
         static_cast<int>(std::lround(offset_m * 1000) + 5000);
}

// A rendered view as LoadFrame (stages/train) loads it from disk: the colour
// through the generator's JPEG encoding, the depth through depth_decode's
// defaults (range, 7x7 median, §6.2.4.2), the annotations from the truth.
train::LoadedFrame ToLoadedFrame(const synth::ViewFrame& vf, const CameraCalibration& cal, int jpeg_quality) {
  train::LoadedFrame f;
  std::vector<uchar> jpeg;
  cv::imencode(".jpg", vf.colour, jpeg, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
  f.bgr = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  cv::Mat raw = vf.depth.clone(), filtered;
  const DepthDecodeOptions dd;
  const double units = 0.001;  // the generator writes uint16 millimetres
  InvalidateOutOfRange(ValidRawRange(units, dd.min_depth_m, dd.max_depth_m), &raw);
  MedianFilterDepth(raw, dd.median_window, 1, &filtered);
  f.depth_m = RawToMetres(filtered, units);
  f.cam = {cal.K(0, 0), cal.K(1, 1), cal.K(0, 2), cal.K(1, 2), cal.K(0, 1)};
  f.cam_to_room = cal.cam_to_room;
  for (const synth::PersonView& pv : vf.truth) {
    std::array<Keypoint2D, kNumJoints> k{};
    for (int j = 0; j < kNumJoints; ++j) {
      const synth::JointView& jv = pv.joints[j];
      if (jv.state == synth::kJointOutside) continue;
      k[j] = {jv.uv.x(), jv.uv.y(), jv.state};
    }
    f.poses.push_back(k);
    f.boxes.push_back({pv.bbox[0], pv.bbox[1], pv.bbox[0] + pv.bbox[2], pv.bbox[1] + pv.bbox[3]});
  }
  return f;
}

const synth::PersonView* FindTruth(const synth::ViewFrame& vf, int id) {
  for (const auto& pv : vf.truth)
    if (pv.person == id) return &pv;
  return nullptr;
}

eval::GtPerson2D ToGt(const synth::PersonView& pv) {
  eval::GtPerson2D g;
  g.box = {pv.bbox[0], pv.bbox[1], pv.bbox[2], pv.bbox[3]};
  for (int j = 0; j < kNumJoints; ++j) {
    if (pv.joints[j].state == synth::kJointOutside) continue;
    g.pose[j] = {pv.joints[j].uv.x(), pv.joints[j].uv.y(), true};
    g.has_pose = true;
  }
  return g;
}

// The candidate's joints in MVOR order (the model's parts carry the names).
eval::Pose2D CandidatePose(const SkeletonCandidate& c) {
  eval::Pose2D p{};
  for (const JointCandidate& jc : c.joints) {
    const int j = JointIndex(jc.joint);
    if (j >= 0) p[j] = {jc.u, jc.v, true};
  }
  return p;
}

// The person scale of PCK (max side of the labelled-joint box).
double Scale(const eval::GtPerson2D& g) {
  const eval::Extent e = eval::PoseExtent(g.pose);
  return e.valid ? std::max(e.x2 - e.x1, e.y2 - e.y1) : 0;
}

// Builds the hand-built model (see the header) from the template person.
Status BuildModels(const Fig51Options& o, const train::LoadedFrame& frame, const features::FeatureOptions& fo,
                   std::array<Pose3dpsModel, 2>* models) {
  FeaturePyramid pyr;
  ORPOSE_RETURN_IF_ERROR(train::FramePyramid(frame, fo, &pyr));
  train::ModelShapeOptions shape;
  shape.mixtures = 1;
  const std::vector<train::PositiveExample> pos = train::ExtractPositives(frame, pyr, shape, kNumJoints, {});
  if (pos.empty() || !pos[0].has_3d())
    return Status::Error("fig-5-1: the template person is not a positive with 3D (all joints in the image and on depth)");
  for (int m = 0; m < 2; ++m) {
    shape.pairwise = kFig51Models[m];
    train::MixtureAssignment mix;
    mix.labels.assign(1, std::vector<int>(kNumJoints, 0));
    Pose3dpsModel model = train::MakeModelShape({pos[0]}, mix, MvorTreeParents(), shape, pyr.descriptors,
                                                pyr.feature_dims, pyr.cell_size);
    const int len = shape.filter_cells * shape.filter_cells * pyr.feature_dims;
    for (int j = 0; j < model.num_parts(); ++j) {
      // Templates: the person's own features, mean removed (a matched filter).
      const float* patch = pos[0].patches.data() + static_cast<size_t>(JointIndex(model.parts[j].joint)) * len;
      double mean = 0;
      for (int i = 0; i < len; ++i) mean += patch[i];
      mean /= len;
      MixtureModel& mm = model.parts[j].mixtures[0];
      for (int i = 0; i < len; ++i) mm.filter[i] = static_cast<float>(patch[i] - mean);
      if (model.parts[j].parent < 0) continue;
      // psi2D [dc, dc^2, dr, dr^2] (§5.2.1); psi3D^4 [|d3D|, dc, dc^2, dr, dr^2] (eq. 5.7).
      for (double& w : mm.deformation) w = w < 0 ? o.quadratic_weight : 0.0;
      const int q = model.pairwise == PairwiseType::kPsi3D4 ? 1 : 0;
      mm.deformation[q + 1] = o.quadratic_weight;
      mm.deformation[q + 3] = o.quadratic_weight;
      if (q) mm.deformation[0] = o.length_weight;
    }
    ORPOSE_RETURN_IF_ERROR(model.Validate());
    (*models)[m] = std::move(model);
  }
  return Status::Ok();
}

struct RenderedFrame {
  synth::FrameResult result;
  train::LoadedFrame loaded;
};

// Which person (0 front, 1 back) joint j of the pose `cp` of a candidate
// matched to person `p` lies on, or -1 (background, outside): p when it is
// PCK-correct for p (thesis protocol; a joint found where it is but hidden
// behind the other person shows the other person's pixels), else the person
// its pixel shows in the rendered label buffer.
int JointOwner(const RenderedFrame& rf, const eval::GtPerson2D& own, int p, const eval::Pose2D& cp, int j) {
  if (!cp[j].present) return -1;
  if (own.pose[j].present && eval::JointCorrect(own, cp, j, eval::PckProtocol::kThesis, 0.2)) return p;
  const synth::ViewFrame& vf = rf.result.views[0];
  const int u = static_cast<int>(std::lround(cp[j].x)), v = static_cast<int>(std::lround(cp[j].y));
  if (u < 0 || v < 0 || u >= vf.render.width || v >= vf.render.height) return -1;
  const uint16_t l = vf.render.label[static_cast<size_t>(v) * vf.render.width + u];
  if (l == synth::kNoLabel || rf.result.labels[l].kind != synth::LabelKind::kPerson) return -1;
  const int id = rf.result.labels[l].person;
  return id == kFrontId ? 0 : id == kBackId ? 1 : -1;
}

// The person a candidate matched to person p has fewer joints on, when it
// has joints on both (Fig. 5.1a: a chain through both people), else -1;
// `count` is how many joints it has on that person (0 when -1).
int MinorityPerson(const RenderedFrame& rf, const eval::GtPerson2D& own, int p, const eval::Pose2D& cp, int* count) {
  int n[2] = {0, 0};
  for (int j = 0; j < kNumJoints; ++j) {
    const int o = JointOwner(rf, own, p, cp, j);
    if (o >= 0) ++n[o];
  }
  *count = std::min(n[0], n[1]);
  return *count == 0 ? -1 : (n[1] < n[0] ? 1 : 0);
}

// Matches, mixing and PCK of one model's candidates (see the header).
ModelFrameResult Measure(const Fig51Options& o, const RenderedFrame& rf, std::vector<SkeletonCandidate> found) {
  ModelFrameResult r;
  if (static_cast<int>(found.size()) > o.top_candidates) found.resize(o.top_candidates);
  r.top = std::move(found);
  const synth::ViewFrame& vf = rf.result.views[0];
  const int ids[2] = {kFrontId, kBackId};
  std::array<eval::GtPerson2D, 2> gt;
  for (int p = 0; p < 2; ++p) gt[p] = ToGt(*FindTruth(vf, ids[p]));
  // One-to-one head/neck matching, greedily by distance.
  struct Pair {
    double d;
    int person, cand;
  };
  std::vector<Pair> pairs;
  for (int p = 0; p < 2; ++p) {
    if (!gt[p].pose[kHead].present || !gt[p].pose[kNeck].present) continue;
    for (size_t c = 0; c < r.top.size(); ++c) {
      const eval::Pose2D cp = CandidatePose(r.top[c]);
      double d = 0;
      for (int j : {kHead, kNeck}) d += std::hypot(cp[j].x - gt[p].pose[j].x, cp[j].y - gt[p].pose[j].y) / 2;
      if (d < o.match_radius * Scale(gt[p])) pairs.push_back({d, p, static_cast<int>(c)});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<char> used(r.top.size(), 0);
  for (const Pair& pr : pairs) {
    if (r.candidate[pr.person] >= 0 || used[pr.cand]) continue;
    r.candidate[pr.person] = pr.cand;
    used[pr.cand] = 1;
  }
  for (int p = 0; p < 2; ++p) {
    PersonScore& s = r.person[p];
    s.matched = r.candidate[p] >= 0;
    if (!s.matched) continue;
    s.counted = kNumJoints;
    MinorityPerson(rf, gt[p], p, CandidatePose(r.top[r.candidate[p]]), &s.mixed);
  }
  // PCK, thesis protocol, over the same candidates.
  std::vector<eval::Detection2D> dt;
  for (size_t c = 0; c < r.top.size(); ++c) {
    eval::Detection2D d;
    d.score = r.top[c].score;
    d.has_pose = true;
    d.pose = CandidatePose(r.top[c]);
    d.joint_extent = eval::PoseExtent(d.pose);
    d.box = {r.top[c].box.x1, r.top[c].box.y1, r.top[c].box.x2 - r.top[c].box.x1, r.top[c].box.y2 - r.top[c].box.y1};
    d.index = static_cast<int>(c);
    dt.push_back(d);
  }
  eval::PckOptions po;
  po.protocol = eval::PckProtocol::kThesis;
  const eval::PckResult pck = eval::EvaluatePck({gt[0], gt[1]}, dt, po);
  for (int p = 0; p < 2; ++p) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (!gt[p].pose[j].present) continue;
      ++r.person[p].labelled;
      const int m = pck.match.at(p);
      r.person[p].correct += m >= 0 && eval::JointCorrect(gt[p], dt[m].pose, j, po.protocol, po.alpha);
    }
  }
  return r;
}

double MinJointDistance(const synth::PersonView& a, const synth::PersonView& b) {
  double best = 1e9;
  for (int i = 0; i < kNumJoints; ++i)
    for (int j = 0; j < kNumJoints; ++j) {
      if (a.joints[i].state == synth::kJointOutside || b.joints[j].state == synth::kJointOutside) continue;
      best = std::min(best, (a.joints[i].uv - b.joints[j].uv).norm());
    }
  return best;
}

// One panel: the frame's colour, both people's ground truth (thin white),
// each person's matched candidate (front cyan, back orange) with the joints
// placed on the other person ringed in red; cropped around the two people.
cv::Mat Panel(const RenderedFrame& rf, const ModelFrameResult& r, const cv::Rect& crop, const std::string& title) {
  cv::Mat img = rf.loaded.bgr.clone();
  const synth::ViewFrame& vf = rf.result.views[0];
  const int ids[2] = {kFrontId, kBackId};
  const cv::Scalar colour[2] = {cv::Scalar(255, 255, 0), cv::Scalar(0, 160, 255)};
  const std::array<eval::GtPerson2D, 2> gt = {ToGt(*FindTruth(vf, kFrontId)), ToGt(*FindTruth(vf, kBackId))};
  for (int p = 0; p < 2; ++p) {
    const synth::PersonView& t = *FindTruth(vf, ids[p]);
    for (auto [a, b] : kSkeletonEdges) {
      if (t.joints[a].state == synth::kJointOutside || t.joints[b].state == synth::kJointOutside) continue;
      cv::line(img, cv::Point2d(t.joints[a].uv.x(), t.joints[a].uv.y()),
               cv::Point2d(t.joints[b].uv.x(), t.joints[b].uv.y()), cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }
  for (int p = 0; p < 2; ++p) {
    if (r.candidate[p] < 0) continue;
    const eval::Pose2D cp = CandidatePose(r.top[r.candidate[p]]);
    for (auto [a, b] : kSkeletonEdges)
      cv::line(img, cv::Point2d(cp[a].x, cp[a].y), cv::Point2d(cp[b].x, cp[b].y), colour[p], 2, cv::LINE_AA);
    int minority_count = 0;
    const int minority = MinorityPerson(rf, gt[p], p, cp, &minority_count);
    for (int j = 0; j < kNumJoints; ++j) {
      cv::circle(img, cv::Point2d(cp[j].x, cp[j].y), 3, colour[p], cv::FILLED, cv::LINE_AA);
      if (minority >= 0 && JointOwner(rf, gt[p], p, cp, j) == minority)
        cv::circle(img, cv::Point2d(cp[j].x, cp[j].y), 8, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
    }
  }
  cv::Mat out = img(crop).clone();
  cv::rectangle(out, cv::Rect(0, 0, out.cols, 22), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(out, title, cv::Point(5, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return out;
}

std::string Pct(int num, int den) {
  if (den == 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * num / den);
  return b;
}

std::string Fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// fig-5-1.md, fig-5-1.csv and the pictures (see RunFig51).
Status WriteOutputs(const Fig51Options& o, const std::vector<RenderedFrame>& frames, const Fig51Result& r) {
  ORPOSE_RETURN_IF_ERROR(MakeDirs(o.out));
  std::ostringstream csv;
  csv << "frame,gap_m,offset_m,variant,depth_gap_m,closest_joints_px";
  for (const char* m : kFig51Models)
    for (const char* p : {"front", "back"})
      csv << "," << m << "_" << p << "_matched," << m << "_" << p << "_mixed," << m << "_" << p << "_counted," << m
          << "_" << p << "_pck_correct," << m << "_" << p << "_pck_labelled";
  csv << "\n";
  for (size_t k = 0; k < r.frames.size(); ++k) {
    const Fig51Frame& f = r.frames[k];
    csv << k + 1 << "," << Fixed(f.gap_m, 3) << "," << Fixed(f.offset_m, 3) << "," << f.variant << ","
        << Fixed(f.depth_gap_m, 3) << ","
        << Fixed(f.min_joint_px, 1);
    for (int m = 0; m < 2; ++m)
      for (const PersonScore& s : f.model[m].person)
        csv << "," << s.matched << "," << s.mixed << "," << s.counted << "," << s.correct << "," << s.labelled;
    csv << "\n";
  }
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(o.out + "/fig-5-1.csv", csv.str()));

  // The pictures: the frames where psi2D mixes most joints more than psi3D^4 (ties: the larger gap).
  std::vector<int> order(r.frames.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  auto mixed = [&](int k, int m) { return r.frames[k].model[m].person[0].mixed + r.frames[k].model[m].person[1].mixed; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const int da = mixed(a, 0) - mixed(a, 1), db = mixed(b, 0) - mixed(b, 1);
    return da != db ? da > db : r.frames[a].gap_m > r.frames[b].gap_m;
  });
  std::vector<std::string> pictures;
  for (int n = 0; n < o.figure_frames && n < static_cast<int>(order.size()); ++n) {
    const int k = order[n];
    const RenderedFrame& rf = frames[k + 1];
    const synth::ViewFrame& vf = rf.result.views[0];
    cv::Rect box;
    for (int id : {kFrontId, kBackId}) {
      const synth::PersonView& t = *FindTruth(vf, id);
      const cv::Rect b(static_cast<int>(t.bbox[0]), static_cast<int>(t.bbox[1]), static_cast<int>(t.bbox[2]),
                       static_cast<int>(t.bbox[3]));
      box = box.area() ? (box | b) : b;
    }
    const int margin = 30;
    box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
          cv::Rect(0, 0, rf.loaded.bgr.cols, rf.loaded.bgr.rows);
    std::vector<cv::Mat> panels;
    for (int m = 0; m < 2; ++m)
      panels.push_back(Panel(rf, r.frames[k].model[m], box,
                             std::string(m ? "psi3D^4" : "psi2D") + ": " + std::to_string(mixed(k, m)) + " mixed"));
    cv::Mat sheet;
    cv::hconcat(panels, sheet);
    std::vector<uchar> png;
    cv::imencode(".png", sheet, png, {cv::IMWRITE_PNG_COMPRESSION, 9});
    const std::string name = "fig-5-1-frame" + std::to_string(k + 1) + ".png";
    ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(o.out + "/" + name, std::string(png.begin(), png.end())));
    pictures.push_back(name);
  }

  std::ostringstream md;
  md << "# Fig. 5.1 on rendered frames: psi2D vs psi3D^4\n\n"
     << "Written by `orpose experiment fig-5-1` (stages/experiments/fig_5_1.h documents the set-up and the "
        "measures). Seed "
     << o.seed << "; " << r.frames.size() << " two-person frames (" << o.gaps_m.size() << " gaps x "
     << o.offsets_m.size() << " sideways offsets of the back person x " << o.variants
     << " pose draws; offsets ";
  for (size_t i = 0; i < o.offsets_m.size(); ++i) md << (i ? ", " : "") << Fixed(o.offsets_m[i], 2);
  md << " m); front person " << Fixed(o.front_distance_m, 2)
     << " m from the camera along the floor, the back person `gap` further along the same direction. One "
        "camera mounted "
     << Fixed(o.camera_height_m, 2) << " m high, 640x480 (a low mount: from a ceiling camera the back person moves up "
        "in the image with the gap and the two no longer overlap).\n\n"
     << "Model: one mixture per part, templates = the mean-subtracted ground-truth features (I-HOG + HDD) of a "
        "third person rendered alone at "
     << Fixed(o.template_distance_m, 2) << " m; pixel terms " << o.quadratic_weight
     << " (dc^2, dr^2), psi3D^4 adds " << o.length_weight
     << " x | ||X_i - X_j|| - a_ij | (eq. 5.7). The two models share every template, bias and mean.\n\n"
     << "*Mixed joints*: joints of a person's matched candidate (head/neck within " << o.match_radius
     << " x the person's scale, one to one, among the best " << o.top_candidates
     << " candidates): a matched candidate with joints on both people (a joint is on its person when PCK-correct "
        "for it, else on the person its pixel shows in the rendered label buffer) has as many mixed joints as it "
        "has on the person it has fewer on; rate over the joints of the matched candidates. *PCK*: thesis protocol "
        "(§5.3.3, alpha 0.2) over the same candidates.\n\n"
     << Fig51Table(o, r) << "\n"
     << "Timings: rendering " << Fixed(r.render_s, 1) << " s, detection " << Fixed(r.detect_s, 1)
     << " s (both models, all frames).\n\n";
  for (const std::string& p : pictures)
    md << "![" << p << "](" << p << ")\n\n";
  if (!pictures.empty())
    md << "Pictures: left psi2D, right psi3D^4; white the ground truth, cyan the front person's matched "
          "candidate, orange the back person's, red rings a candidate's joints on the person it has fewer joints on. Shown: the "
          "frames where psi2D mixes the most joints more than psi3D^4.\n";
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(o.out + "/fig-5-1.md", md.str()));
  return Status::Ok();
}

}  // namespace

bool Fig51Options::Check(std::string* why) const {
  auto fail = [why](const std::string& m) {
    *why = m;
    return false;
  };
  if (gaps_m.empty() || offsets_m.empty()) return fail("gaps_m and offsets_m must not be empty");
  for (double g : gaps_m)
    if (!(g > 0 && g < 4)) return fail("gaps_m: every gap must be in (0, 4) m");
  for (double s : offsets_m)
    if (!(std::abs(s) < 2)) return fail("offsets_m: every offset must be in (-2, 2) m");
  for (size_t a = 0; a < gaps_m.size(); ++a)
    for (size_t b = 0; b < a; ++b)
      if (std::lround(gaps_m[a] * 1000) == std::lround(gaps_m[b] * 1000)) return fail("gaps_m: duplicate gap");
  for (size_t a = 0; a < offsets_m.size(); ++a)
    for (size_t b = 0; b < a; ++b)
      if (std::lround(offsets_m[a] * 1000) == std::lround(offsets_m[b] * 1000)) return fail("offsets_m: duplicate offset");
  if (!(front_distance_m > 0.5) || !(template_distance_m > 0.5)) return fail("front/template distance must be > 0.5 m");
  if (!(camera_height_m > aim_height_m) || !(aim_height_m > 0)) return fail("need camera_height_m > aim_height_m > 0");
  if (top_candidates < 1) return fail("top_candidates must be >= 1");
  if (!(match_radius > 0)) return fail("match_radius must be > 0");
  if (!(quadratic_weight < 0)) return fail("quadratic_weight must be < 0 (a concave deformation, model.h)");
  if (!(length_weight <= 0)) return fail("length_weight must be <= 0");
  if (figure_frames < 0) return fail("figure_frames must be >= 0");
  if (variants < 1 || variants > 10) return fail("variants must be in [1, 10]");
  return true;
}

double MixingRate(const std::vector<Fig51Frame>& frames, int model) {
  int mixed = 0, counted = 0;
  for (const Fig51Frame& f : frames)
    for (const PersonScore& s : f.model[model].person) {
      mixed += s.mixed;
      counted += s.counted;
    }
  return counted ? static_cast<double>(mixed) / counted : std::nan("");
}

std::string Fig51Table(const Fig51Options& o, const Fig51Result& result) {
  std::map<double, std::vector<const Fig51Frame*>> by_gap;
  for (const Fig51Frame& f : result.frames) by_gap[f.gap_m].push_back(&f);
  std::ostringstream s;
  s << "| gap (m) | depth gap, necks (m) | closest joints (px) | frames | model | mixed joints (%) "
       "| frames with mixing | persons matched | PCK front (%) | PCK back (%) |\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  auto rows = [&](const std::string& label, const std::vector<const Fig51Frame*>& fs) {
    double dz = 0, px = 0;
    for (const Fig51Frame* f : fs) {
      dz += f->depth_gap_m / fs.size();
      px += f->min_joint_px / fs.size();
    }
    for (int m = 0; m < 2; ++m) {
      int mixed = 0, counted = 0, with = 0, matched = 0, c[2] = {0, 0}, l[2] = {0, 0};
      for (const Fig51Frame* f : fs) {
        int frame_mixed = 0;
        for (int p = 0; p < 2; ++p) {
          const PersonScore& ps = f->model[m].person[p];
          mixed += ps.mixed;
          counted += ps.counted;
          frame_mixed += ps.mixed;
          matched += ps.matched;
          c[p] += ps.correct;
          l[p] += ps.labelled;
        }
        with += frame_mixed > 0;
      }
      s << "| " << label << " | " << Fixed(dz, 2) << " | " << Fixed(px, 0) << " | " << fs.size() << " | "
        << (m ? "psi3D^4" : "psi2D") << " | " << Pct(mixed, counted) << " (" << mixed << "/" << counted << ") | "
        << with << " | " << matched << "/" << 2 * fs.size() << " | " << Pct(c[0], l[0]) << " | " << Pct(c[1], l[1])
        << " |\n";
    }
  };
  std::vector<const Fig51Frame*> all;
  for (const auto& [gap, fs] : by_gap) {
    rows(Fixed(gap, 2), fs);
    all.insert(all.end(), fs.begin(), fs.end());
  }
  rows("all", all);
  (void)o;
  return s.str();
}

Status RunFig51(const Fig51Options& o, Fig51Result* out) {
  std::string why;
  if (!o.Check(&why)) return Status::Error("fig-5-1: " + why);
  *out = Fig51Result();
  const Clock::time_point t0 = Clock::now();
  // The room and one camera: the generator's defaults, our mount.
  synth::SynthOptions so;
  so.seed = o.seed;
  so.cameras.num_cameras = 1;
  so.people.min_people = 0;
  so.people.max_people = 0;
  so.timeline.annotated_frames = 0;
  so.timeline.negative_frames = 1;
  synth::GroupPlan plan;
  ORPOSE_RETURN_IF_ERROR(synth::PlanGroup(so, 0, nullptr, &plan));
  const Layout lay = MakeLayout(o);
  const V2 aim = lay.At(o.aim_distance_m, 0);
  plan.rig.cameras[0].cam_to_room = LookAt(V3(lay.camera.x(), lay.camera.y(), o.camera_height_m),
                                           V3(aim.x(), aim.y(), o.aim_height_m));
  const CameraCalibration& cal = plan.rig.cameras[0];
  // Frame 0: the template person alone; then one frame per (gap, offset).
  std::vector<std::vector<synth::StagedPerson>> staged;
  staged.push_back({MakePerson(kTemplateId, lay.At(o.template_distance_m, 0), lay.camera, o.seed, 0)});
  struct Config {
    double gap, offset;
    int variant;
  };
  std::vector<Config> configs;
  std::vector<int> numbers = {0};
  for (double gap : o.gaps_m)
    for (double off : o.offsets_m)
      for (int v = 0; v < o.variants; ++v) {
        const int key = ConfigKey(gap, off, v);
        configs.push_back({gap, off, v});
        numbers.push_back(key);
        staged.push_back({MakePerson(kFrontId, lay.At(o.front_distance_m, 0), lay.camera, o.seed, key),
                          MakePerson(kBackId, lay.At(o.front_distance_m + gap, off), lay.camera, o.seed, key)});
      }
  // Frame numbers from the configuration: a configuration gets the same sensor noise in any grid.
  ORPOSE_RETURN_IF_ERROR(synth::StageFrames(staged, so.timeline.fps, o.clearance_m, &plan, numbers));
  std::vector<RenderedFrame> frames(staged.size());
  for (size_t i = 0; i < staged.size(); ++i) {
    synth::RenderFrame(so, plan, static_cast<int>(i), &frames[i].result);
    frames[i].loaded = ToLoadedFrame(frames[i].result.views[0], cal, so.sensor.jpeg_quality);
    const synth::ViewFrame& vf = frames[i].result.views[0];
    const int need[2] = {i == 0 ? kTemplateId : kFrontId, i == 0 ? kTemplateId : kBackId};
    for (int id : need) {
      const synth::PersonView* t = FindTruth(vf, id);
      if (!t || t->joints[kHead].state == synth::kJointOutside || t->joints[kNeck].state == synth::kJointOutside)
        return Status::Error("fig-5-1: staged frame " + std::to_string(i) + ": person " + std::to_string(id) +
                             "'s head or neck is outside the image (move the camera or the people)");
    }
  }
  out->render_s = Since(t0);
  // The two models from the template person.
  features::FeatureOptions fo;
  fo.descriptors = {"ihog", "hdd"};
  fo.levels_per_octave = 5;
  std::array<Pose3dpsModel, 2> models;
  ORPOSE_RETURN_IF_ERROR(BuildModels(o, frames[0].loaded, fo, &models));
  InferOptions infer;
  infer.detection.threshold = -1e9;  // every configuration is ranked; the measures look at the best few
  const Clock::time_point t1 = Clock::now();
  for (size_t k = 0; k < configs.size(); ++k) {
    const RenderedFrame& rf = frames[k + 1];
    Fig51Frame f;
    f.gap_m = configs[k].gap;
    f.offset_m = configs[k].offset;
    f.variant = configs[k].variant;
    const synth::PersonView& front = *FindTruth(rf.result.views[0], kFrontId);
    const synth::PersonView& back = *FindTruth(rf.result.views[0], kBackId);
    f.depth_gap_m = back.joints[kNeck].z - front.joints[kNeck].z;
    f.min_joint_px = MinJointDistance(front, back);
    for (int m = 0; m < 2; ++m) {
      const Clock::time_point td = Clock::now();
      std::vector<SkeletonCandidate> found;
      ORPOSE_RETURN_IF_ERROR(train::DetectFrame(models[m], rf.loaded, fo, infer, &found));
      f.model[m] = Measure(o, rf, std::move(found));
      f.model[m].seconds = Since(td);
    }
    out->frames.push_back(std::move(f));
  }
  out->detect_s = Since(t1);
  if (o.out.empty()) return Status::Ok();

  return WriteOutputs(o, frames, *out);
}

}  // namespace orpose::experiments
