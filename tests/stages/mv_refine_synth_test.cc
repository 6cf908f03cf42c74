// The refinement on rendered people (the synthetic generator's demo: 3
// ceiling views, 3 frames, 3-4 people each): take each ground-truth 3D
// skeleton, perturb its free joints by 10-20 cm (head and neck by up to 3 cm:
// they stay fixed, as in the thesis), refine with eq. 6.2 on the rendered,
// sensor-modelled, median-filtered depth and on synthetic confidence maps,
// and check that the joints move back towards the truth.
//
// The confidence maps are the one stand-in for a trained part model
// (mv_refine_test_util.h: Gaussian blobs at every person's true joint
// projections, Platt (-1, 0), the distance transform of the stage);
// everything else is what the stage computes. μ: the mean part lengths of
// the dataset's people ("from training").
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "stages/mv_refine/confidence.h"
#include "stages/mv_refine/energy.h"
#include "stages/mv_refine/part_lengths.h"
#include "stages/mv_refine/refine.h"
#include "tests/stages/mv_refine_test_util.h"

namespace orpose::mvrefine {
namespace {

using fusion::Joints3;

struct Config {
  const char* name;
  double lambda_conf, lambda_depth;
  bool polish = false;
  bool thesis_schedule = false;  // (3, 50) first; else (5, 10), (7, 2), (7, 1) cm
  int drop_view = -1;            // a view missing from the frame
  int no_depth_view = -1;        // a view without depth
  bool solo_maps = false;        // maps with this person's blobs only (an idealised detector)
  double depth_offset_m = 0;
};

struct Outcome {
  double before = 0, after = 0, energy_before = 0, energy_after = 0, ms = 0;
  int n = 0, persons = 0, polish_accepted = 0;
};

// Free-joint errors before/after over every ground-truth person of the demo.
Outcome RunConfig(const Config& cfg, const PartLengths& lengths) {
  const mvtest::SynthScene& s = mvtest::Demo();
  std::mt19937 rng(2024);  // the same perturbations for every configuration
  std::uniform_real_distribution<double> mag(0.10, 0.20), small(0, 0.03);
  std::normal_distribution<double> dir(0, 1);
  auto random_offset = [&](double m) {
    Eigen::Vector3d d(dir(rng), dir(rng), dir(rng));
    return Eigen::Vector3d(d.normalized() * m);
  };
  EnergyOptions eo;
  eo.lambda_conf = cfg.lambda_conf;
  eo.lambda_depth = cfg.lambda_depth;
  eo.depth_offset_m = cfg.depth_offset_m;
  eo.lengths = lengths;
  RefineOptions ro;  // the thesis's schedule by default
  if (!cfg.thesis_schedule) {
    ro.label_counts = {5, 7, 7};
    ro.label_steps_m = {0.10, 0.02, 0.01};
  }
  ro.fixed.fill(false);
  ro.fixed[kHead] = ro.fixed[kNeck] = true;
  ro.polish = cfg.polish;
  Outcome o;
  for (size_t pi = 0; pi < s.persons.size(); ++pi) {
    const mvtest::GtPerson& p = s.persons[pi];
    Joints3 init = p.room;
    for (int j = 0; j < kNumJoints; ++j) init[j] += random_offset(ro.fixed[j] ? small(rng) : mag(rng));
    std::vector<ViewInput> views;
    for (int c = 0; c < s.rec.num_cameras(); ++c) {
      if (c == cfg.drop_view) continue;
      ViewInput v;
      v.camera = &s.rec.calibration().cameras[c];
      if (c != cfg.no_depth_view) v.depth = s.depth.at(p.group)[c];
      if (cfg.lambda_conf > 0) {
        const ScoreMaps maps = mvtest::SyntheticScoreMaps(s, p.group, c, 0.75, cfg.solo_maps ? int(pi) : -1);
        const ScoreLevel& l = maps.levels[0];
        // As the stage does: Platt (here (-1, 0)), then the distance transform (its default 0.05).
        for (int j = 0; j < kNumJoints; ++j) v.conf[j] = ScoreMapConfidence({l.maps[j]}, maps.cell_size / l.scale, {-1, 0}, 0.05);
      }
      views.push_back(v);
    }
    const MultiViewEnergy energy(views, eo);
    const RefineResult r = RefineSkeleton(init, energy, ro);
    for (int j = 0; j < kNumJoints; ++j) {
      if (ro.fixed[j]) continue;
      o.before += (init[j] - p.room[j]).norm();
      o.after += (r.joints[j] - p.room[j]).norm();
      ++o.n;
    }
    o.energy_before += r.energy_before;
    o.energy_after += r.energy_after;
    for (double t : r.round_seconds) o.ms += 1e3 * t;
    o.ms += 1e3 * r.polish_seconds;
    o.polish_accepted += r.polish_accepted;
    ++o.persons;
  }
  o.before /= o.n;
  o.after /= o.n;
  o.ms /= o.persons;
  return o;
}

PartLengths DemoLengths() {
  std::vector<Joints3> poses;
  for (const mvtest::GtPerson& p : mvtest::Demo().persons) poses.push_back(p.room);
  PartLengths l;
  EXPECT_TRUE(MeanPartLengths(poses, &l).ok());
  return l;
}

TEST(MvRefineSynth, MovesPerturbedSkeletonsBackTowardsTheRenderedPeople) {
  ASSERT_GE(mvtest::Demo().persons.size(), 6u);
  const PartLengths lengths = DemoLengths();
  Config full{"conf + depth + lengths", 2, 0.5};
  std::vector<Config> configs;
  auto add = [&](Config c) { configs.push_back(c); };
  add(full);
  Config c = full;
  c.name = "conf + depth + lengths, polish";
  c.polish = true;
  add(c);
  add({"conf + lengths (no depth)", 2, 0});
  add({"conf + lengths (no depth), polish", 2, 0, true});
  add({"depth + lengths (no conf)", 0, 0.5});
  add({"depth + lengths (no conf), polish", 0, 0.5, true});
  c = full;
  c.name = "full, depth offset 8 cm";
  c.depth_offset_m = 0.08;
  add(c);
  c = full;
  c.name = "full, cam3 missing";
  c.drop_view = 2;
  add(c);
  c = full;
  c.name = "full, cam2 without depth";
  c.no_depth_view = 1;
  add(c);
  c = full;
  c.name = "full, maps of this person only";
  c.solo_maps = true;
  add(c);
  for (Config t : std::vector<Config>{{"THESIS (3,50) first: full", 2, 0.5, false, true},
                                      {"THESIS (3,50) first: full, polish", 2, 0.5, true, true},
                                      {"THESIS (3,50) first: conf + lengths", 2, 0, false, true},
                                      {"THESIS (3,50) first: depth + lengths", 0, 0.5, false, true},
                                      {"THESIS (3,50) first: full, own maps", 2, 0.5, false, true, -1, -1, true}})
    add(t);
  std::printf("\n%-40s %7s %8s %8s %9s %9s %8s %7s\n", "energy (schedule (5,10),(7,2),(7,1))", "persons", "err0 cm",
              "err cm", "E0", "E", "ms/pers", "polish+");
  std::map<std::string, Outcome> out;
  for (const Config& cfg : configs) {
    const Outcome o = RunConfig(cfg, lengths);
    out[cfg.name] = o;
    std::printf("%-40s %7d %8.2f %8.2f %9.2f %9.2f %8.2f %7d\n", cfg.name, o.persons, 100 * o.before, 100 * o.after,
                o.energy_before, o.energy_after, o.ms, o.polish_accepted);
    EXPECT_LT(o.energy_after, o.energy_before) << cfg.name;
  }
  auto ratio = [&](const char* name) { return out[name].after / out[name].before; };
  // With the part evidence, most of the 10-20 cm perturbation is undone...
  EXPECT_LT(ratio("conf + depth + lengths"), 0.5);
  EXPECT_LT(ratio("conf + depth + lengths, polish"), 0.5);
  EXPECT_LT(ratio("conf + lengths (no depth)"), 0.5);
  EXPECT_LT(ratio("full, maps of this person only"), 0.5);
  // ...also when a view is missing or has no depth: the others refine the frame.
  EXPECT_LT(ratio("full, cam3 missing"), 0.6);
  EXPECT_LT(ratio("full, cam2 without depth"), 0.6);
  // Measured, not asserted: depth and lengths alone pull joints onto whatever
  // surface the views agree on (error grows), and the thesis's (3, 50 cm)
  // first round lets joints jump onto neighbours' parts (see the table).
}

}  // namespace
}  // namespace orpose::mvrefine
