// Fig. 5.1 (thesis §5.2): on rendered frames where two people are close in
// the image but apart in depth, the 3D pairwise term psi3D^4 (eq. 5.7) chains
// fewer parts of the other person into a skeleton than psi2D (§5.2.1) with
// the same templates (stages/experiments/fig_5_1.h).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "datasets/staging.h"
#include "stages/experiments/fig_5_1.h"

namespace orpose::experiments {
namespace {

// The staging API the experiment places its people with (datasets/staging.h).
TEST(StageFrames, RendersTheGivenPeopleWhereTheyWerePutAndRefusesFurniture) {
  synth::SynthOptions so;
  so.cameras.num_cameras = 1;
  so.people.max_people = 0;
  so.timeline.annotated_frames = 0;
  synth::GroupPlan plan;
  ASSERT_TRUE(synth::PlanGroup(so, 0, nullptr, &plan).ok());
  synth::StagedPerson a;
  a.id = 4;
  a.pose.root = {-1.5, 1.8};
  a.pose.yaw = 0.3;
  ASSERT_TRUE(synth::StageFrames({{a}, {}}, 15, 0.3, &plan).ok());
  ASSERT_EQ(plan.frames.size(), 2u);
  EXPECT_EQ(plan.negative[0], 0);
  EXPECT_EQ(plan.negative[1], 1);
  synth::FrameResult fr;
  synth::RenderFrame(so, plan, 0, &fr);
  ASSERT_EQ(fr.people.size(), 1u);
  EXPECT_EQ(fr.people[0].id, 4);
  const synth::BodyJoints j = synth::ForwardKinematics(a.shape, a.pose);
  for (int k = 0; k < synth::kNumBodyJoints; ++k) EXPECT_LT((fr.people[0].joints[k] - j[k]).norm(), 1e-9);
  synth::StagedPerson on_table = a;
  on_table.pose.root = {0, 0};
  const Status st = synth::StageFrames({{on_table}}, 15, 0.3, &plan);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("furniture"), std::string::npos) << st.message();
  EXPECT_FALSE(synth::StageFrames({{a, a}}, 15, 0.3, &plan).ok()) << "duplicate ids";
}

TEST(Fig51, Psi3D4MixesFewerJointsOfTheOtherPersonThanPsi2DAtALargeDepthGap) {
  Fig51Options o;
  o.out = "";
  o.gaps_m = {1.2, 1.5};  // the back person 1.1-1.4 m deeper, at the default 6 sideways offsets
  o.variants = 1;
  Fig51Result r;
  const auto t0 = std::chrono::steady_clock::now();
  const Status st = RunFig51(o, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(r.frames.size(), 2 * o.offsets_m.size());
  std::printf("%s", Fig51Table(o, r).c_str());
  for (const Fig51Frame& f : r.frames) {
    EXPECT_GT(f.depth_gap_m, 1.0) << "the back person is well behind";
    EXPECT_LT(f.min_joint_px, 60) << "and close in the image";
  }
  const double m2d = MixingRate(r.frames, 0), m3d = MixingRate(r.frames, 1);
  ASSERT_FALSE(std::isnan(m2d));
  ASSERT_FALSE(std::isnan(m3d));
  EXPECT_GT(m2d, 0) << "psi2D mixes the two people here (the situation of Fig. 5.1a)";
  EXPECT_LT(m3d, m2d) << "psi3D^4 keeps them apart (Fig. 5.1b)";
  std::printf("mixing psi2D %.3f, psi3D^4 %.3f, %.1f s\n", m2d, m3d,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

}  // namespace
}  // namespace orpose::experiments
