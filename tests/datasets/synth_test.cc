// The synthetic generator: determinism, ground truth against the rendered
// buffers, the MVOR-compatible JSON, and the depth noise model at 1-4 m.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "datasets/generator.h"
#include "datasets/sensor_model.h"
#include "datasets/synth_config.h"
#include "io/atomic_file.h"
#include "io/mvor_annotations.h"
#include "io/recording.h"

namespace orpose::synth {
namespace {

namespace fs = std::filesystem;

SynthOptions Demo() {
  SynthOptions o;
  Status st = LoadSynthConfig(std::string(ORPOSE_SOURCE_DIR) + "/configs/synth/demo.yaml", &o);
  EXPECT_TRUE(st.ok()) << st.message();
  return o;
}

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("orpose_synth_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

std::string Slurp(const std::string& path) {
  std::string s;
  EXPECT_TRUE(ReadFileToString(path, &s).ok()) << path;
  return s;
}

TEST(SynthTest, SameSeedSameBytesWhateverTheThreads) {
  SynthOptions o = Demo();
  const std::string a = TempDir("a"), b = TempDir("b");
  ASSERT_TRUE(GenerateDataset(o, a, nullptr).ok());
  o.threads = 3;
  ASSERT_TRUE(GenerateDataset(o, b, nullptr).ok());
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file() || e.path().filename() == "synth.yaml") continue;
    const std::string rel = fs::relative(e.path(), a).string();
    ASSERT_TRUE(fs::exists(fs::path(b) / rel)) << rel;
    EXPECT_EQ(Slurp(e.path().string()), Slurp((fs::path(b) / rel).string())) << rel;
    ++files;
  }
  EXPECT_GT(files, 20);
  // Another seed gives other bytes.
  o.seed = 8;
  const std::string c = TempDir("c");
  ASSERT_TRUE(GenerateDataset(o, c, nullptr).ok());
  EXPECT_NE(Slurp(a + "/day1/cam1/depth/" + fs::path(fs::directory_iterator(a + "/day1/cam1/depth")->path()).filename().string()),
            Slurp(c + "/day1/cam1/depth/" + fs::path(fs::directory_iterator(c + "/day1/cam1/depth")->path()).filename().string()));
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(c);
}

TEST(SynthTest, OutputReadsBackAsRecordingAndMvorAnnotations) {
  const SynthOptions o = Demo();
  const std::string dir = TempDir("rb");
  GenerateSummary sum;
  ASSERT_TRUE(GenerateDataset(o, dir, &sum).ok());
  EXPECT_EQ(sum.view_frames, 3 * (o.timeline.annotated_frames + o.timeline.negative_frames));
  EXPECT_GE(sum.negatives, 1);
  Recording rec;
  Status st = Recording::Open(dir + "/day1", &rec);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(rec.num_cameras(), 3);
  EXPECT_EQ(rec.num_groups(), o.timeline.annotated_frames + o.timeline.negative_frames);
  EXPECT_TRUE(rec.info().registered_depth);
  MvorAnnotations ann;
  st = ReadMvorAnnotations(dir + "/annotations.json", &ann);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(ann.images.size(), 3u * rec.num_groups());
  EXPECT_EQ(static_cast<int>(ann.persons2d.size()), sum.annotations);
  EXPECT_GT(ann.persons2d.size(), 3u);
  EXPECT_GT(ann.persons3d.size(), 0u);
  for (const MvorImage& im : ann.images) {
    EXPECT_TRUE(fs::exists(dir + "/" + im.file_name)) << im.file_name;
    const cv::Mat depth = cv::imread(dir + "/day1/cam" + std::to_string(im.decoded.camera) + "/depth/" +
                                         fs::path(im.file_name).stem().string() + ".png", cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.type(), CV_16UC1);
    EXPECT_GT(cv::countNonZero(depth), depth.total() / 2) << "most pixels have depth";
  }
  // 3D joints in camera-1 coordinates project onto their own 2D keypoints.
  const RigCalibration& rig = rec.calibration();
  int checked = 0;
  for (const MvorPerson3D& p3 : ann.persons3d) {
    for (int c = 0; c < 3; ++c) {
      for (int idx : ann.PersonsInImage(p3.image_ids[c])) {
        const MvorPerson2D& p2 = ann.persons2d[idx];
        if (p2.person_id != p3.person_id) continue;
        for (int j = 0; j < kNumJoints; ++j) {
          if (p2.keypoints[j].v == 0) continue;
          const Eigen::Vector3d room = rig.cameras[0].CameraToRoom(p3.joints[j].position);
          const Eigen::Vector2d uv = rig.cameras[c].Project(room);
          EXPECT_NEAR(uv.x(), p2.keypoints[j].x, 0.5);
          EXPECT_NEAR(uv.y(), p2.keypoints[j].y, 0.5);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 20);
  fs::remove_all(dir);
}

// Every visible joint lies on its person's rendered surface; every joint on
// its person's rendered surface is flagged visible (the flags come from the
// buffers); the sensor depth agrees where valid.
TEST(SynthTest, VisibleJointsLieOnTheRenderedPerson) {
  const SynthOptions o = Demo();
  GroupPlan plan;
  ASSERT_TRUE(PlanGroup(o, 0, nullptr, &plan).ok());
  int visible = 0, occluded = 0, sensor_checked = 0;
  for (size_t i = 0; i < plan.frames.size(); ++i) {
    FrameResult fr;
    RenderFrame(o, plan, static_cast<int>(i), &fr);
    for (size_t c = 0; c < fr.views.size(); ++c) {
      const ViewFrame& v = fr.views[c];
      for (const PersonView& pv : v.truth) {
        const PlacedPerson* pp = nullptr;
        for (const auto& p : fr.people)
          if (p.id == pv.person) pp = &p;
        ASSERT_NE(pp, nullptr);
        for (int j = 0; j < kNumBodyJoints; ++j) {
          const JointView& jv = pv.joints[j];
          if (jv.state == kJointOutside) continue;
          const int u = int(std::lround(jv.uv.x())), y = int(std::lround(jv.uv.y()));
          const size_t k = size_t(y) * v.render.width + u;
          const uint16_t lab = v.render.label[k];
          const double tol = kJointSurfaceRadius[j] * std::max(1.0, pp->shape.build) + kVisibilityTolerance;
          const bool on_person = lab != kNoLabel && fr.labels[lab].person == pv.person &&
                                 std::abs(v.render.depth[k] - jv.z) <= tol;
          EXPECT_EQ(on_person, jv.state == kJointVisible) << "joint " << j;
          if (jv.state == kJointVisible) {
            ++visible;
            EXPECT_LE(std::abs(v.render.depth[k] - jv.z), 0.25) << "within a few cm of the body surface";
            const uint16_t mm = v.depth.at<uint16_t>(y, u);
            if (mm > 0) {
              EXPECT_NEAR(mm * 1e-3, jv.z, tol + 0.1) << "sensor depth at a visible joint";
              ++sensor_checked;
            }
          } else {
            ++occluded;
          }
        }
      }
    }
  }
  EXPECT_GT(visible, 30);
  EXPECT_GT(occluded, 3);
  EXPECT_GT(sensor_checked, 20);
}

// A person standing behind the CT gantry is difficult; the same person in
// the open is not; and the flag matches the rendered pixel counts.
TEST(SynthTest, DifficultFlagFollowsRenderedOcclusion) {
  SynthOptions o = Demo();
  o.scene.jitter = 0;
  GroupPlan plan;
  ASSERT_TRUE(PlanGroup(o, 0, nullptr, &plan).ok());
  // One camera at the foot end, looking along +x over the table at the gantry.
  CameraCalibration cam = plan.rig.cameras[0];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d pos(-2.8, 0, 1.7), target(2.0, 0, 1.0);
  const Eigen::Vector3d z = (target - pos).normalized(), x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  T.linear() << x, z.cross(x), z;
  T.translation() = pos;
  cam.cam_to_room = T;
  plan.rig.cameras = {cam};
  plan.tracks.clear();
  BodyShape shape;
  shape.height = 1.7;
  auto render_at = [&](double px, double py) {
    PersonTrack tr;
    tr.id = 0;
    tr.shape = shape;
    tr.t_enter = -1;
    tr.t_leave = 1e9;
    MotionSegment d;
    d.kind = MotionSegment::kDwell;
    d.t0 = -1;
    d.t1 = 1e9;
    d.pose.root = {px, py};
    d.pose.yaw = M_PI;
    tr.segments = {d};
    plan.tracks = {tr};
    FrameResult fr;
    RenderFrame(o, plan, 0, &fr);
    EXPECT_EQ(fr.views[0].truth.size(), 1u);
    return fr.views[0].truth.empty() ? PersonView() : fr.views[0].truth[0];
  };
  const PersonView open = render_at(-0.3, 1.0);  // beside the table, facing the camera
  EXPECT_FALSE(open.difficult) << open.UpperOccludedFraction();
  EXPECT_LT(open.UpperOccludedFraction(), 0.2);
  EXPECT_EQ(open.joints[kHead].state, kJointVisible);
  const PersonView hidden = render_at(2.35, 0.6);  // behind the gantry, beside its bore
  EXPECT_TRUE(hidden.difficult) << hidden.UpperOccludedFraction();
  EXPECT_GT(hidden.UpperOccludedFraction(), 0.5);
  for (const PersonView& pv : {open, hidden}) {
    const bool head_occ = pv.head_visible * 2 < pv.head_pixels;
    EXPECT_EQ(pv.difficult, head_occ || pv.upper_visible * 2 < pv.upper_pixels);
  }
}

// Khoshelham & Elberink 2012: sigma_z = z^2 sigma_d / (f b), steps z^2 / (8 f b).
void ExpectSameTruth(const std::vector<PersonView>& a, const std::vector<PersonView>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].person, b[k].person);
    EXPECT_EQ(a[k].bbox, b[k].bbox);
    EXPECT_EQ(a[k].upper_pixels, b[k].upper_pixels);
    EXPECT_EQ(a[k].upper_visible, b[k].upper_visible);
    EXPECT_EQ(a[k].head_pixels, b[k].head_pixels);
    EXPECT_EQ(a[k].head_visible, b[k].head_visible);
    EXPECT_EQ(a[k].annotated, b[k].annotated);
    EXPECT_EQ(a[k].difficult, b[k].difficult);
    for (int j = 0; j < kNumBodyJoints; ++j) {
      EXPECT_EQ(a[k].joints[j].state, b[k].joints[j].state);
      EXPECT_EQ(a[k].joints[j].uv, b[k].joints[j].uv);
    }
  }
}

// The per-person solo render restricted to the projected bounding box gives
// exactly the truth of the reference whole-image path, for every person of
// several frames (people partly outside the image included), and for a
// camera so close that the near plane clips a person (whole-image fallback).
TEST(SynthTest, BoundingBoxTruthMatchesFullImageReference) {
  SynthOptions o = Demo();
  GroupPlan plan;
  ASSERT_TRUE(PlanGroup(o, 0, nullptr, &plan).ok());
  RenderFrameOptions ref;
  ref.full_image_truth = true;
  int people = 0, clipped = 0;
  const int n = static_cast<int>(plan.frames.size());
  for (int i = 0; i < n; i += std::max(1, n / 8)) {
    FrameResult fast, slow;
    RenderFrame(o, plan, i, &fast);
    RenderFrame(o, plan, i, &slow, ref);
    ASSERT_EQ(fast.views.size(), slow.views.size());
    for (size_t c = 0; c < fast.views.size(); ++c) {
      ExpectSameTruth(fast.views[c].truth, slow.views[c].truth);
      EXPECT_EQ(fast.views[c].render.label, slow.views[c].render.label);
      EXPECT_EQ(0, cv::norm(fast.views[c].depth, slow.views[c].depth, cv::NORM_INF));
      EXPECT_EQ(0, cv::norm(fast.views[c].colour, slow.views[c].colour, cv::NORM_INF));
      for (const PersonView& pv : fast.views[c].truth) {
        ++people;
        clipped += pv.bbox[0] == 0 || pv.bbox[1] == 0 ||
                   pv.bbox[0] + pv.bbox[2] == fast.views[c].render.width ||
                   pv.bbox[1] + pv.bbox[3] == fast.views[c].render.height;
      }
    }
  }
  EXPECT_GT(people, 5);
  std::printf("compared %d person views, %d touching the image border\n", people, clipped);

  // A camera right in front of a person's chest: near-plane clipping.
  FrameResult fr;
  int i = 0;
  for (; i < n; ++i) {
    RenderFrame(o, plan, i, &fr);
    if (!fr.people.empty()) break;
  }
  ASSERT_LT(i, n);
  const PlacedPerson& p = fr.people[0];
  CameraCalibration cam = plan.rig.cameras[0];
  const Eigen::Vector3d chest = (p.joints[kNeck] + p.joints[kLeftHip] + p.joints[kRightHip]) / 3;
  const Eigen::Vector3d pos = chest + Eigen::Vector3d(0.02, 0.0, 0.0);
  const Eigen::Vector3d z = (chest + Eigen::Vector3d(-1, 0, 0) - pos).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  cam.cam_to_room.linear() << x, z.cross(x), z;
  cam.cam_to_room.translation() = pos;
  const PinholeView view = PinholeView::FromCalibration(cam);
  ScreenRect rect;
  EXPECT_FALSE(PersonScreenRect(fr.mesh, p.tri_first, p.tri_last, view, kPersonRectMargin, &rect));
  RenderBuffers full, scratch;
  full.Reset(view.width, view.height, true);
  Rasterize(plan.static_mesh, view, &full);
  Rasterize(fr.mesh, view, &full);
  ExpectSameTruth(ComputeViewTruth(fr.mesh, fr.labels, fr.people, view, full, o.min_visible_pixels, &scratch),
                  ComputeViewTruth(fr.mesh, fr.labels, fr.people, view, full, o.min_visible_pixels, &scratch, true));
}

void ExpectSameViews(const FrameResult& a, const FrameResult& b) {
  ASSERT_EQ(a.views.size(), b.views.size());
  for (size_t c = 0; c < a.views.size(); ++c) {
    const ViewFrame& u = a.views[c];
    const ViewFrame& v = b.views[c];
    EXPECT_EQ(u.render.width, v.render.width);
    EXPECT_EQ(u.render.height, v.render.height);
    // Bitwise (inf == inf; a NaN would differ).
    ASSERT_EQ(u.render.depth.size(), v.render.depth.size());
    EXPECT_EQ(0, std::memcmp(u.render.depth.data(), v.render.depth.data(), u.render.depth.size() * sizeof(float)))
        << "view " << c;
    EXPECT_EQ(u.render.label, v.render.label) << "view " << c;
    ASSERT_EQ(u.render.colour.size(), v.render.colour.size());
    EXPECT_EQ(0, std::memcmp(u.render.colour.data(), v.render.colour.data(), u.render.colour.size() * sizeof(float)))
        << "view " << c;
    EXPECT_EQ(0, cv::norm(u.depth, v.depth, cv::NORM_INF)) << "view " << c;
    EXPECT_EQ(0, cv::norm(u.colour, v.colour, cv::NORM_INF)) << "view " << c;
    ExpectSameTruth(u.truth, v.truth);
  }
}

// The static layer (the room and furniture rendered once per camera pose and
// copied into every view-frame, GroupPlan::static_layers) gives the same
// bytes as drawing the static mesh into every view-frame and projector view;
// and the fast depth model the same as the reference one. A moved camera or
// a changed static mesh is rendered afresh, not served stale.
TEST(SynthTest, StaticLayerCacheGivesTheSameBytesAsRenderingWithoutIt) {
  SynthOptions o = Demo();
  GroupPlan plan;
  ASSERT_TRUE(PlanGroup(o, 0, nullptr, &plan).ok());
  RenderFrameOptions uncached;
  uncached.static_cache = false;
  uncached.reference_sensor = true;
  const int n = static_cast<int>(plan.frames.size());
  int people = 0;
  for (int i = 0; i < n; ++i) {
    FrameResult fast, slow;
    RenderFrame(o, plan, i, &fast);
    RenderFrame(o, plan, i, &slow, uncached);
    ExpectSameViews(fast, slow);
    people += static_cast<int>(fast.people.size());
  }
  EXPECT_GT(people, 0);
  const size_t cams = plan.rig.cameras.size();
  EXPECT_EQ(plan.static_layers->misses(), static_cast<int64_t>(2 * cams)) << "camera + projector view per camera";
  EXPECT_EQ(plan.static_layers->hits(), static_cast<int64_t>(2 * cams * (n - 1)));

  // A copy of the plan shares the cache; moving its first camera renders a new layer.
  GroupPlan moved = plan;
  moved.rig.cameras[0].cam_to_room.translation() += Eigen::Vector3d(0.3, -0.2, 0.0);
  const int64_t misses = plan.static_layers->misses();
  FrameResult a, b;
  RenderFrame(o, moved, n - 1, &a);
  RenderFrame(o, moved, n - 1, &b, uncached);
  ExpectSameViews(a, b);
  EXPECT_EQ(moved.static_layers->misses(), misses + 2);
  // So does a changed static mesh (another colour, another position).
  moved.static_mesh.colour[0] = Eigen::Vector3f(1, 0, 1);
  moved.static_mesh.position[1] += Eigen::Vector3f(0.01f, 0, 0);
  RenderFrame(o, moved, n - 1, &a);
  RenderFrame(o, moved, n - 1, &b, uncached);
  ExpectSameViews(a, b);
  EXPECT_EQ(moved.static_layers->misses(), misses + 2 + 2 * static_cast<int64_t>(cams));
  // No projector shadows: no projector layers.
  o.sensor.projector_shadows = false;
  GroupPlan flat = plan;
  flat.static_layers = std::make_shared<StaticLayerCache>();
  RenderFrame(o, flat, n - 1, &a);
  RenderFrame(o, flat, n - 1, &b, uncached);
  ExpectSameViews(a, b);
  EXPECT_EQ(flat.static_layers->misses(), static_cast<int64_t>(cams));
}

// The restructured depth model gives the reference's bytes for every option
// the table and the vectorised pass depend on, on rendered views and on
// buffers with holes, NaNs, tiny and far depths and unknown labels.
TEST(SensorModelTest, FastDepthModelMatchesTheReference) {
  const SynthOptions base = Demo();
  GroupPlan plan;
  ASSERT_TRUE(PlanGroup(base, 0, nullptr, &plan).ok());
  FrameResult fr;
  int i = 0;
  for (; i < static_cast<int>(plan.frames.size()); ++i) {
    RenderFrame(base, plan, i, &fr);
    if (!fr.people.empty()) break;
  }
  ASSERT_FALSE(fr.people.empty());
  std::vector<SensorOptions> variants(1, base.sensor);
  auto add = [&](auto change) {
    SensorOptions s = base.sensor;
    change(&s);
    variants.push_back(s);
  };
  add([](SensorOptions* s) { s->subpixel = 1; });
  add([](SensorOptions* s) { s->subpixel = 10; s->sigma_disparity_px = 0.3; });
  add([](SensorOptions* s) { s->sigma_disparity_px = 0; });
  add([](SensorOptions* s) { s->min_range_m = 1.7; s->max_range_m = 3.1; });
  add([](SensorOptions* s) { s->projector_shadows = false; });
  add([](SensorOptions* s) { s->baseline_m = 0.3; s->focal_px = 1500; });
  add([](SensorOptions* s) { s->dark_ir_threshold = 0.9; s->dark_dropout = 1; s->specular_dropout = 1; });
  add([](SensorOptions* s) { s->grazing_cos = 0.7; s->flying_pixel_prob = 1; });
  add([](SensorOptions* s) { s->grazing_cos = 0.1 + 1e-9; s->flying_pixel_prob = 0; });
  for (size_t c = 0; c < fr.views.size(); ++c) {
    const PinholeView view = PinholeView::FromCalibration(plan.rig.cameras[c]);
    RenderBuffers proj;
    proj.Reset(view.width, view.height, false);
    const PinholeView pv = view.Shifted(Eigen::Vector3f(static_cast<float>(base.sensor.baseline_m), 0, 0));
    Rasterize(plan.static_mesh, pv, &proj);
    Rasterize(fr.mesh, pv, &proj);
    for (size_t k = 0; k < variants.size(); ++k) {
      const uint64_t seed = 1000 * c + k;
      const cv::Mat fast = SimulateDepth(fr.views[c].render, proj, view, fr.labels, variants[k], seed);
      const cv::Mat ref = SimulateDepthReference(fr.views[c].render, proj, view, fr.labels, variants[k], seed);
      EXPECT_EQ(0, cv::countNonZero(fast != ref)) << "view " << c << ", variant " << k;
      if (k == 0) {
        EXPECT_GT(cv::countNonZero(fast), static_cast<int>(fast.total() / 2));
      }
    }
  }
  // Odd buffers: small, with infinities, NaNs, depths at and below the near
  // plane and beyond range, labels unknown to the table; no projector.
  RenderBuffers odd;
  odd.Reset(37, 23, true);
  Rng rng(7);
  for (size_t p = 0; p < odd.depth.size(); ++p) {
    const double u = rng.Uniform();
    odd.depth[p] = u < 0.1   ? std::numeric_limits<float>::infinity()
                   : u < 0.15 ? std::numeric_limits<float>::quiet_NaN()
                   : u < 0.2  ? static_cast<float>(rng.Uniform(0.0, 0.06))
                   : u < 0.25 ? static_cast<float>(rng.Uniform(4.4, 30.0))
                              : static_cast<float>(1.0 + 0.02 * (p % 37) + rng.Uniform(0.0, 0.3));
    odd.label[p] = static_cast<uint16_t>(rng.Uniform() < 0.1 ? kNoLabel : rng.Int(0, static_cast<int>(fr.labels.size()) + 3));
  }
  PinholeView small;
  small.width = 37;
  small.height = 23;
  small.fx = small.fy = 30;
  small.cx = 18;
  small.cy = 11;
  for (size_t k = 0; k < variants.size(); ++k) {
    const cv::Mat fast = SimulateDepth(odd, RenderBuffers(), small, fr.labels, variants[k], k);
    const cv::Mat ref = SimulateDepthReference(odd, RenderBuffers(), small, fr.labels, variants[k], k);
    EXPECT_EQ(0, cv::countNonZero(fast != ref)) << "odd buffer, variant " << k;
  }
}

TEST(SensorModelTest, DepthNoiseFollowsTheStructuredLightModel) {
  SensorOptions s;
  std::printf("   z [m]   step [mm]   model std [mm]   measured std [mm]   bias [mm]\n");
  for (double z : {1.0, 2.0, 3.0, 4.0}) {
    Rng rng(SeedOf({42, uint64_t(z * 10)}));
    const int n = 200000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      // Spread over one step so the quantisation phase is uniform, as on a tilted wall.
      const double zt = z + rng.Uniform(-0.05, 0.05);
      const double e = MeasureDepth(zt, s, &rng) - zt;
      sum += e;
      sum2 += e * e;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    const double model = DepthNoiseStdModel(z, s);
    std::printf("   %.1f     %6.2f       %7.2f          %7.2f           %+.2f\n", z, 1e3 * DepthStep(z, s),
                1e3 * model, 1e3 * sd, 1e3 * mean);
    EXPECT_NEAR(sd, model, 0.1 * model) << "z = " << z;
    EXPECT_LT(std::abs(mean), 0.1 * model + 1e-4);
  }
  // The standard deviation grows with z^2.
  EXPECT_NEAR(DepthNoiseStdModel(4, s) / DepthNoiseStdModel(1, s), 16, 0.5);
  // Steps of 1/8 px: measured depths at 3 m take few distinct values.
  Rng rng(1);
  std::set<int> values;
  for (int i = 0; i < 1000; ++i) values.insert(int(std::lround(MeasureDepth(3.0, s, &rng) * 1e4)));
  EXPECT_LT(values.size(), 8u);
  EXPECT_EQ(MeasureDepth(6.0, s, &rng), 0.0) << "beyond range";
}

TEST(SynthConfigTest, IsStrict) {
  const std::string dir = TempDir("cfg");
  fs::create_directories(dir);
  std::ofstream(dir + "/bad.yaml") << "seed: 3\ncameras:\n  num_camras: 2\n";
  SynthOptions o;
  const Status st = LoadSynthConfig(dir + "/bad.yaml", &o);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("num_camras"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find(":3:"), std::string::npos) << st.message();
  fs::remove_all(dir);
}

TEST(SynthConfigTest, PresetsLoad) {
  for (const char* name : {"demo", "sv-ct", "mv-ct", "seq", "day", "mvor"}) {
    SynthOptions o;
    const Status st = LoadSynthConfig(std::string(ORPOSE_SOURCE_DIR) + "/configs/synth/" + name + ".yaml", &o);
    EXPECT_TRUE(st.ok()) << name << ": " << st.message();
  }
}

}  // namespace
}  // namespace orpose::synth
