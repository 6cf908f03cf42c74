// The generator: plans each group (furniture, cameras, people, frame times),
// renders view-frames, simulates the sensor and writes recordings and ground
// truth in the formats real data uses (ARCHITECTURE.md "On disk"):
//
//   DIR/synth.yaml                   the effective config (every default filled in)
//   DIR/annotations.json             MVOR-style ground truth of every group (ground_truth.h)
//   DIR/day<g>/recording.yaml        io/recording.h, registered_depth: true
//   DIR/day<g>/calibration.yaml      io/calibration.h, room frame of §6.2.3
//   DIR/day<g>/cam<c>/color/FFFFFF.jpg   8-bit colour (JPEG)
//   DIR/day<g>/cam<c>/depth/FFFFFF.png   uint16 mm, 0 = invalid
//   DIR/day<g>/cam<c>/timestamps.txt     "<stem> <seconds since start>"
//
// The JSON's file names ("day1/cam2/color/000017.jpg") are relative to DIR,
// as MVOR's are relative to its root. Every random draw is seeded from
// (seed, group[, frame, camera]) so the bytes do not depend on the thread
// count or the order frames are rendered in.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "datasets/ground_truth.h"
#include "datasets/motion.h"
#include "datasets/renderer.h"
#include "datasets/scene.h"
#include "datasets/synth_config.h"
#include "io/calibration.h"
#include "io/mvor_annotations.h"

namespace orpose::synth {

struct GroupPlan {
  int day = 1;  // 1-based group number
  Scene scene;
  RigCalibration rig;
  Mesh static_mesh;
  std::vector<PersonTrack> tracks;
  std::vector<int> frames;      // frame numbers (file stems)
  std::vector<double> times;    // seconds since the group's start
  std::vector<uint8_t> negative;  // planned as a frame with nobody in the room
  std::vector<std::vector<PlacedPerson>> fixed_people;  // layout mvor: the real poses per frame
  std::string start_time;
  // static_mesh rendered per camera pose (renderer.h), filled on first use
  // and shared by copies of the plan and by the generator's workers.
  std::shared_ptr<StaticLayerCache> static_layers = std::make_shared<StaticLayerCache>();
};

// The MVOR poses, when the config uses them (loaded once, shared by groups).
struct MvorSource {
  MvorAnnotations ann;
  RigCalibration rig;  // room frame: ours
  std::vector<int> days;
  // day -> (frame, multiview index) sorted by frame
  std::map<int, std::vector<std::pair<int, int>>> frames;
  std::map<std::string, std::vector<int>> persons;  // multiview id -> persons3d indices
};

// Plans group `g` (0-based).
Status PlanGroup(const SynthOptions& o, int g, const MvorSource* mvor, GroupPlan* plan);
int NumGroups(const SynthOptions& o, const MvorSource* mvor);
Status LoadMvorSource(const SynthOptions& o, std::unique_ptr<MvorSource>* out);

struct ViewFrame {
  cv::Mat colour;  // 8-bit BGR after the sensor model (before JPEG)
  cv::Mat depth;   // uint16 mm, 0 = invalid
  RenderBuffers render;  // noise-free depth, labels and colour
  std::vector<PersonView> truth;
};

struct FrameResult {
  std::vector<PlacedPerson> people;
  std::vector<Label> labels;  // static + this frame's people
  Mesh mesh;                  // static + people
  std::vector<ViewFrame> views;
};

// CPU time of the calling thread, seconds (clock_gettime(CLOCK_THREAD_CPUTIME_ID)):
// unlike wall time, not inflated by other processes on a shared machine.
double ThreadCpuSeconds();

// CPU time (ThreadCpuSeconds) per phase of RenderFrame, summed over calls
// (the benchmark's profile).
struct RenderTimings {
  enum Phase { kPeopleMesh, kStaticLayer, kPeopleRaster, kProjector, kDepth, kColour, kTruth, kNumPhases };
  static const char* Name(int phase);
  double seconds[kNumPhases] = {};
  int view_frames = 0;
};

// Switches that never change the output (benchmarks and tests use them).
struct RenderFrameOptions {
  bool full_image_truth = false;  // reference path of ComputeViewTruth (whole-image solo renders)
  // false: draw the static mesh into every view-frame (and projector view)
  // instead of copying GroupPlan::static_layers.
  bool static_cache = true;
  // true: the reference depth model (SimulateDepthReference).
  bool reference_sensor = false;
  RenderTimings* timings = nullptr;  // when set, RenderFrame adds its phases' CPU time
};

// Renders frame i of the plan in every view: each view (and its projector
// view) starts from a copy of plan.static_layers' render of the room for that
// camera pose and draws the frame's people on top; then the sensor model and
// the ground truth. Thread-safe for one plan and several FrameResults.
void RenderFrame(const SynthOptions& o, const GroupPlan& plan, int i, FrameResult* out,
                 const RenderFrameOptions& ro = {});

struct GenerateSummary {
  int groups = 0, view_frames = 0, annotations = 0, negatives = 0;
  double seconds = 0;
  int64_t bytes = 0;
};

// Writes the whole dataset under out_dir.
Status GenerateDataset(const SynthOptions& o, const std::string& out_dir, GenerateSummary* summary);

}  // namespace orpose::synth
