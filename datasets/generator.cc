#include "datasets/generator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <time.h>
#include <map>
#include <memory>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "io/atomic_file.h"
#include "io/config_node.h"
#include "io/mvor_annotations.h"
#include "io/recording.h"

namespace orpose::synth {
namespace {

using V3 = Eigen::Vector3d;

// Seed purposes, so streams never collide.
enum : uint64_t { kSeedGroup = 1, kSeedDepth = 2, kSeedColour = 3, kSeedMvorShape = 4 };

Eigen::Isometry3d LookAt(const V3& pos, const V3& target) {
  const V3 z = (target - pos).normalized();
  const V3 x = z.cross(V3::UnitZ()).normalized();
  const V3 y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << x, y, z;
  T.translation() = pos;
  return T;
}

RigCalibration BuildRig(const SynthOptions& o, int g, Rng* rng) {
  const auto& c = o.cameras;
  // Ceiling positions (x, y) around the table, cf. the MVOR rig.
  static const double kFixed[6][2] = {{-2.4, 1.3}, {2.0, -2.3}, {-0.4, 2.6}, {2.4, 2.2}, {-2.6, -1.8}, {0.5, -2.6}};
  static const double kMoving[3][2] = {{-2.4, 1.3}, {0.5, 2.5}, {-2.4, -1.9}};
  RigCalibration rig;
  const int n = c.layout == "moving" ? 1 : c.num_cameras;
  for (int k = 0; k < n; ++k) {
    const double* xy = c.layout == "moving" ? kMoving[g % 3] : kFixed[k % 6];
    const double j = c.position_jitter_m;
    const V3 pos(xy[0] + rng->Uniform(-j, j), xy[1] + rng->Uniform(-j, j), c.mount_height_m + rng->Uniform(-j, j) / 2);
    const V3 target = V3(c.look_at[0], c.look_at[1], c.look_at[2]) +
                      V3(rng->Uniform(-0.15, 0.15), rng->Uniform(-0.15, 0.15), rng->Uniform(-0.1, 0.1));
    CameraCalibration cam;
    cam.name = "cam" + std::to_string(k + 1);
    cam.width = c.width;
    cam.height = c.height;
    const double f = c.focal_px * (c.width / 640.0) * (1 + rng->Uniform(-c.focal_jitter, c.focal_jitter));
    cam.K << f, 0, (c.width - 1) / 2.0 + rng->Uniform(-3, 3), 0, f * (1 + rng->Uniform(-0.002, 0.002)),
        (c.height - 1) / 2.0 + rng->Uniform(-3, 3), 0, 0, 1;
    cam.apply_distortion = false;
    cam.cam_to_room = LookAt(pos, target);
    rig.cameras.push_back(cam);
  }
  return rig;
}

double ParseIso(const std::string& s) {
  int Y = 2015, M = 4, D = 1, h = 0, m = 0;
  double sec = 0;
  std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%lf", &Y, &M, &D, &h, &m, &sec);
  std::tm tm{};
  tm.tm_year = Y - 1900;
  tm.tm_mon = M - 1;
  tm.tm_mday = D;
  tm.tm_hour = h;
  tm.tm_min = m;
  return static_cast<double>(timegm(&tm)) + sec;
}

std::string FormatTime(double t, bool iso) {
  const auto whole = static_cast<std::time_t>(std::floor(t));
  const int micros = static_cast<int>(std::lround((t - std::floor(t)) * 1e6)) % 1000000;
  std::tm tm{};
  gmtime_r(&whole, &tm);
  char buf[64];
  if (iso) {
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                  tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, micros / 1000);
  } else {
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02d %02d:%02d:%02d.%06d", tm.tm_year + 1900, tm.tm_mon + 1,
                  tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, micros);
  }
  return buf;
}

std::string Stem(int frame) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", frame);
  return buf;
}

bool AnyoneIn(const std::vector<PersonTrack>& tracks, double t) {
  for (const auto& tr : tracks)
    if (t >= tr.t_enter && t < tr.t_leave) return true;
  return false;
}

// Legs and missing joints for a real MVOR upper-body pose (room frame, ours).
BodyJoints CompleteMvorPose(const MvorPerson3D& p, const Eigen::Isometry3d& cam1_to_room) {
  BodyJoints j;
  for (int k = 0; k < kNumJoints; ++k) j[k] = cam1_to_room * p.joints[k].position;
  const V3 up = V3::UnitZ();
  if (p.joints[kNeck].v == 0) j[kNeck] = (j[kLeftShoulder] + j[kRightShoulder]) / 2 + 0.05 * up;
  if (p.joints[kHead].v == 0) j[kHead] = j[kNeck] + 0.11 * up;
  for (int s = 0; s < 2; ++s) {
    const int el = s ? kRightElbow : kLeftElbow, wr = s ? kRightWrist : kLeftWrist;
    const int hand = s ? kRightHand : kLeftHand;
    if (p.extra[s].v != 0) {
      j[hand] = cam1_to_room * p.extra[s].position;
    } else {
      const V3 d = j[wr] - j[el];
      j[hand] = j[wr] + 0.087 * (d.norm() > 1e-6 ? d.normalized() : V3(-up));
    }
    const int hip = s ? kRightHip : kLeftHip;
    const double hz = std::max(0.3, j[hip].z());
    j[s ? kRightKnee : kLeftKnee] = V3(j[hip].x(), j[hip].y(), 0.52 * hz + 0.02);
    j[s ? kRightAnkle : kLeftAnkle] = V3(j[hip].x(), j[hip].y(), 0.075);
  }
  return j;
}

}  // namespace


Status LoadMvorSource(const SynthOptions& o, std::unique_ptr<MvorSource>* out) {
  auto src = std::make_unique<MvorSource>();
  ORPOSE_RETURN_IF_ERROR(ReadMvorAnnotations(o.mvor.json, &src->ann));
  ORPOSE_RETURN_IF_ERROR(ImportMvorCalibration(o.mvor.json, 0, &src->rig));
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.linear() = Eigen::AngleAxisd(o.mvor.room_yaw, V3::UnitZ()).toRotationMatrix();
  shift.translation() = V3(o.mvor.room_offset[0], o.mvor.room_offset[1], o.mvor.room_offset[2]);
  for (auto& cam : src->rig.cameras) cam.cam_to_room = shift * cam.cam_to_room;
  for (size_t i = 0; i < src->ann.persons3d.size(); ++i)
    src->persons[src->ann.persons3d[i].multiview_id].push_back(static_cast<int>(i));
  for (size_t m = 0; m < src->ann.multiview.size(); ++m) {
    const auto& mv = src->ann.multiview[m];
    if (!src->persons.count(mv.id) || mv.image_ids.size() != src->rig.cameras.size()) continue;
    MvorImageId id;
    DecodeMvorImageId(mv.image_ids[0], &id);
    src->frames[id.day].push_back({id.frame, static_cast<int>(m)});
  }
  for (auto& [day, list] : src->frames) {
    std::sort(list.begin(), list.end());
    if (o.mvor.max_frames > 0 && static_cast<int>(list.size()) > o.mvor.max_frames) list.resize(o.mvor.max_frames);
    src->days.push_back(day);
  }
  if (src->days.empty()) return Status::Error("'" + o.mvor.json + "': no multi-view frame with 3D poses");
  *out = std::move(src);
  return Status::Ok();
}

int NumGroups(const SynthOptions& o, const MvorSource* mvor) {
  return mvor ? static_cast<int>(mvor->days.size()) : o.timeline.groups;
}

Status PlanGroup(const SynthOptions& o, int g, const MvorSource* mvor, GroupPlan* plan) {
  Rng rng(SeedOf({static_cast<uint64_t>(o.seed), kSeedGroup, static_cast<uint64_t>(g)}));
  GroupPlan p;
  p.day = mvor ? mvor->days.at(g) : g + 1;
  p.start_time = FormatTime(ParseIso(o.timeline.start_time) + 86400.0 * (p.day - 1), true);
  p.scene = BuildOperatingRoom(o.scene, &rng);
  p.rig = mvor ? mvor->rig : BuildRig(o, g, &rng);
  p.static_mesh = TessellateAll(p.scene.primitives, p.scene.labels, Lighting{});
  const auto& tl = o.timeline;
  if (mvor) {
    const Eigen::Isometry3d cam1 = p.rig.cameras[0].cam_to_room;
    for (const auto& [frame, m] : mvor->frames.at(p.day)) {
      p.frames.push_back(frame);
      p.times.push_back(frame / tl.fps);
      p.negative.push_back(0);
      std::vector<PlacedPerson> people;
      for (int idx : mvor->persons.at(mvor->ann.multiview[m].id)) {
        const MvorPerson3D& a = mvor->ann.persons3d[idx];
        PlacedPerson pp;
        pp.id = a.person_id;
        Rng shape_rng(SeedOf({static_cast<uint64_t>(o.seed), kSeedMvorShape, static_cast<uint64_t>(p.day),
                              static_cast<uint64_t>(a.person_id)}));
        pp.shape = RandomBodyShape(&shape_rng, o.people.apron_fraction);
        pp.joints = CompleteMvorPose(a, cam1);
        pp.shape.height = std::max(1.5, std::min(2.0, pp.joints[kHead].z() + 0.12));
        people.push_back(pp);
      }
      p.fixed_people.push_back(people);
    }
    *plan = std::move(p);
    return Status::Ok();
  }
  double duration = tl.duration_s;
  int n_seq = 0;
  if (tl.sampling == "sequence") {
    n_seq = rng.Int(tl.frames_min, tl.frames_max);
    duration = n_seq / tl.fps;
  }
  p.tracks = PlanPeople(p.scene, o.people, duration, &rng);
  if (tl.sampling == "sequence") {
    for (int f = 0; f < n_seq; ++f) {
      p.frames.push_back(f);
      p.times.push_back(f / tl.fps);
      p.negative.push_back(!AnyoneIn(p.tracks, f / tl.fps));
    }
  } else {
    const int n_all = std::max(1, static_cast<int>(std::floor(duration * tl.fps)));
    std::map<int, uint8_t> chosen;
    auto draw = [&](int want, bool occupied) {
      int got = 0;
      for (int tries = 0; got < want && tries < 200 * (want + 1); ++tries) {
        const int f = rng.Int(0, n_all - 1);
        if (chosen.count(f) || AnyoneIn(p.tracks, f / tl.fps) != occupied) continue;
        chosen[f] = occupied ? 0 : 1;
        ++got;
      }
    };
    draw(tl.annotated_frames, true);
    draw(tl.negative_frames, false);
    for (const auto& [f, neg] : chosen) {
      p.frames.push_back(f);
      p.times.push_back(f / tl.fps);
      p.negative.push_back(neg);
    }
  }
  *plan = std::move(p);
  return Status::Ok();
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const char* RenderTimings::Name(int phase) {
  static const char* const kNames[kNumPhases] = {
      "people meshes (pose, tessellate, light)", "static layer (room + furniture)", "rasterise people",
      "projector view (shadows)", "SimulateDepth", "SimulateColour", "ComputeViewTruth"};
  return phase >= 0 && phase < kNumPhases ? kNames[phase] : "?";
}

void RenderFrame(const SynthOptions& o, const GroupPlan& plan, int i, FrameResult* out,
                 const RenderFrameOptions& ro) {
  double t_lap = ro.timings ? ThreadCpuSeconds() : 0;
  auto lap = [&](int phase) {
    if (!ro.timings) return;
    const double now = ThreadCpuSeconds();
    ro.timings->seconds[phase] += now - t_lap;
    t_lap = now;
  };
  out->labels = plan.scene.labels;
  out->people.clear();
  out->mesh = Mesh();
  if (!plan.fixed_people.empty()) {
    out->people = plan.fixed_people.at(i);
  } else {
    for (const PersonTrack& tr : plan.tracks) {
      PoseParams pose;
      if (!PoseAt(tr, plan.times[i], o.people.blend_s, &pose)) continue;
      PlacedPerson pp;
      pp.id = tr.id;
      pp.shape = tr.shape;
      pp.joints = ForwardKinematics(tr.shape, pose);
      out->people.push_back(pp);
    }
  }
  const Lighting light;
  for (PlacedPerson& pp : out->people) {
    std::vector<Primitive> prims;
    BodyPrimitives(pp.shape, pp.joints, pp.id, &out->labels, &prims);
    pp.tri_first = out->mesh.num_triangles();
    for (const Primitive& pr : prims) TessellatePrimitive(pr, out->labels[pr.label].material, light, &out->mesh);
    pp.tri_last = out->mesh.num_triangles();
  }
  const uint64_t seed = static_cast<uint64_t>(o.seed), g = static_cast<uint64_t>(plan.day),
                 f = static_cast<uint64_t>(plan.frames[i]);
  const bool cached = ro.static_cache && plan.static_layers != nullptr;
  const uint64_t fingerprint = cached ? MeshFingerprint(plan.static_mesh) : 0;
  lap(RenderTimings::kPeopleMesh);
  out->views.resize(plan.rig.cameras.size());
  RenderBuffers proj, scratch;
  for (size_t c = 0; c < plan.rig.cameras.size(); ++c) {
    const PinholeView view = PinholeView::FromCalibration(plan.rig.cameras[c]);
    ViewFrame& vf = out->views[c];
    // Static layer, then the people on top (same bytes either way).
    if (cached) {
      vf.render = *plan.static_layers->Get(plan.static_mesh, fingerprint, view, true);
    } else {
      vf.render.Reset(view.width, view.height, true);
      Rasterize(plan.static_mesh, view, &vf.render);
    }
    lap(RenderTimings::kStaticLayer);
    Rasterize(out->mesh, view, &vf.render);
    lap(RenderTimings::kPeopleRaster);
    if (o.sensor.projector_shadows) {
      const PinholeView pv = view.Shifted(Eigen::Vector3f(static_cast<float>(o.sensor.baseline_m), 0, 0));
      if (cached) {
        proj = *plan.static_layers->Get(plan.static_mesh, fingerprint, pv, false);
      } else {
        proj.Reset(view.width, view.height, false);
        Rasterize(plan.static_mesh, pv, &proj);
      }
      Rasterize(out->mesh, pv, &proj);
    }
    lap(RenderTimings::kProjector);
    const uint64_t depth_seed = SeedOf({seed, kSeedDepth, g, f, c}), colour_seed = SeedOf({seed, kSeedColour, g, f, c});
    vf.depth = ro.reference_sensor ? SimulateDepthReference(vf.render, proj, view, out->labels, o.sensor, depth_seed)
                                   : SimulateDepth(vf.render, proj, view, out->labels, o.sensor, depth_seed);
    lap(RenderTimings::kDepth);
    vf.colour = SimulateColour(vf.render, o.sensor, colour_seed);
    lap(RenderTimings::kColour);
    vf.truth = ComputeViewTruth(out->mesh, out->labels, out->people, view, vf.render, o.min_visible_pixels, &scratch,
                                ro.full_image_truth);
    lap(RenderTimings::kTruth);
    if (ro.timings) ++ro.timings->view_frames;
  }
}

namespace {

struct FrameRecord {
  std::vector<PlacedPerson> people;
  std::vector<std::vector<PersonView>> truth;  // per view
  int64_t bytes = 0;
  Status status;
};

Status EncodeAndWrite(const std::string& path, const cv::Mat& img, const std::vector<int>& params, int64_t* bytes) {
  std::vector<uchar> buf;
  const std::string ext = path.substr(path.rfind('.'));
  if (!cv::imencode(ext, img, buf, params)) return Status::Error("cannot encode '" + path + "'");
  *bytes += static_cast<int64_t>(buf.size());
  return WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace

Status GenerateDataset(const SynthOptions& o, const std::string& out_dir, GenerateSummary* summary) {
  const auto t_start = std::chrono::steady_clock::now();
  std::unique_ptr<MvorSource> mvor;
  if (o.cameras.layout == "mvor") ORPOSE_RETURN_IF_ERROR(LoadMvorSource(o, &mvor));
  ORPOSE_RETURN_IF_ERROR(MakeDirs(out_dir));
  ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(out_dir + "/synth.yaml",
                                         "# Written by `orpose synth`: the effective config.\n" + ToYaml(OptionsToNode(o))));
  MvorJsonWriter writer;
  GenerateSummary sum;
  nlohmann::json per_day = nlohmann::json::object(), first_cams;
  std::vector<std::string> day_names;
  const int groups = NumGroups(o, mvor.get());
  for (int g = 0; g < groups; ++g) {
    GroupPlan plan;
    ORPOSE_RETURN_IF_ERROR(PlanGroup(o, g, mvor.get(), &plan));
    const std::string day = "day" + std::to_string(plan.day);
    const std::string dir = out_dir + "/" + day;
    day_names.push_back(o.name + "_" + day);
    const nlohmann::json cams = MvorCamParams(plan.rig);
    if (g == 0) first_cams = cams;
    per_day[day] = cams;
    RecordingInfo info;
    info.name = o.name + "_" + day;
    info.fps = o.timeline.fps;
    info.start_time = plan.start_time;
    info.registered_depth = true;
    info.calibration = "calibration.yaml";
    for (const auto& cam : plan.rig.cameras) {
      ORPOSE_RETURN_IF_ERROR(MakeDirs(dir + "/" + cam.name + "/color"));
      ORPOSE_RETURN_IF_ERROR(MakeDirs(dir + "/" + cam.name + "/depth"));
      info.cameras.push_back({cam.name, cam.name + "/timestamps.txt"});
    }
    ORPOSE_RETURN_IF_ERROR(WriteCalibrationYaml(dir + "/calibration.yaml", plan.rig));

    const int n = static_cast<int>(plan.frames.size());
    std::vector<FrameRecord> records(n);
    std::atomic<int> next{0};
    auto worker = [&] {
      FrameResult fr;
      for (int i = next++; i < n; i = next++) {
        RenderFrame(o, plan, i, &fr);
        FrameRecord& rec = records[i];
        rec.people = fr.people;
        for (size_t c = 0; c < fr.views.size() && rec.status.ok(); ++c) {
          const std::string base = dir + "/" + plan.rig.cameras[c].name;
          const std::string stem = Stem(plan.frames[i]);
          rec.status = EncodeAndWrite(base + "/color/" + stem + ".jpg", fr.views[c].colour,
                                      {cv::IMWRITE_JPEG_QUALITY, o.sensor.jpeg_quality}, &rec.bytes);
          if (rec.status.ok())
            rec.status = EncodeAndWrite(base + "/depth/" + stem + ".png", fr.views[c].depth,
                                        {cv::IMWRITE_PNG_COMPRESSION, o.png_compression}, &rec.bytes);
          rec.truth.push_back(fr.views[c].truth);
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < o.threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();

    for (size_t c = 0; c < plan.rig.cameras.size(); ++c) {
      std::string ts = "# frame stem, seconds since start_time\n";
      for (int i = 0; i < n; ++i) {
        char line[64];
        std::snprintf(line, sizeof line, "%s %.6f\n", Stem(plan.frames[i]).c_str(), plan.times[i]);
        ts += line;
      }
      ORPOSE_RETURN_IF_ERROR(WriteFileAtomic(dir + "/" + plan.rig.cameras[c].name + "/timestamps.txt", ts));
    }
    ORPOSE_RETURN_IF_ERROR(WriteRecordingYaml(dir + "/recording.yaml", info));

    const double t0 = ParseIso(plan.start_time);
    const Eigen::Isometry3d cam1 = plan.rig.cameras[0].cam_to_room;
    for (int i = 0; i < n; ++i) {
      FrameRecord& rec = records[i];
      ORPOSE_RETURN_IF_ERROR(rec.status);
      sum.bytes += rec.bytes;
      std::vector<int64_t> ids;
      for (size_t c = 0; c < plan.rig.cameras.size(); ++c) {
        const std::string cam = plan.rig.cameras[c].name;
        ids.push_back(writer.AddImage(plan.day, static_cast<int>(c) + 1, plan.frames[i],
                                      day + "/" + cam + "/color/" + Stem(plan.frames[i]) + ".jpg",
                                      FormatTime(t0 + plan.times[i], false), plan.rig.cameras[c].width,
                                      plan.rig.cameras[c].height));
      }
      writer.AddMultiview(ids);
      bool any = false;
      for (const PlacedPerson& pp : rec.people) {
        std::vector<int> views;
        for (size_t c = 0; c < rec.truth.size(); ++c)
          for (const PersonView& pv : rec.truth[c])
            if (pv.person == pp.id && pv.annotated) {
              writer.AddPerson2D(ids[c], pv, pp.shape.role);
              views.push_back(static_cast<int>(c));
              ++sum.annotations;
            }
        if (!views.empty()) writer.AddPerson3D(ids, pp, cam1, views);
        any = any || !views.empty();
      }
      sum.negatives += rec.people.empty();
      sum.view_frames += static_cast<int>(plan.rig.cameras.size());
    }
    ++sum.groups;
  }
  writer.SetCameras(first_cams, per_day);
  writer.SetDays(day_names);
  ORPOSE_RETURN_IF_ERROR(writer.Write(out_dir + "/annotations.json"));
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (summary) *summary = sum;
  return Status::Ok();
}

}  // namespace orpose::synth
