// Staged frames: chosen people at chosen poses in a planned room, for
// experiments that need a controlled configuration (two people one behind the
// other, a person at a given distance) rather than the timelines PlanPeople
// draws. The room, its furniture and the cameras stay those of PlanGroup;
// only who stands where changes. RenderFrame renders a staged plan like any
// other (it takes GroupPlan::fixed_people, as for the real MVOR poses), so
// the pixels, the sensor model and the ground truth are the generator's own.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "datasets/body_model.h"
#include "datasets/generator.h"
#include "io/status.h"

namespace orpose::synth {

// One person placed by the caller: its body and its pose (PoseParams::root
// is the floor position of the pelvis in the room, PoseParams::yaw the
// facing direction; joint limits are applied when staged).
struct StagedPerson {
  int id = 0;  // person id in the labels and the ground truth (unique within a frame)
  BodyShape shape;
  PoseParams pose;
};

// Replaces the timeline of `plan` (from PlanGroup) by one frame per entry of
// `frames`, each showing exactly its people (GroupPlan::fixed_people);
// PlanPeople's tracks are dropped. Frame numbers (the file stems, and the
// sensor noise's seeds with the group and camera) are `numbers` when given
// (one per frame, distinct, >= 0: a frame then renders the same bytes
// whichever other frames are staged with it), else 0, 1, ...; times are
// number / fps. A frame without people is a negative frame. Errors: a
// duplicate id within a frame, bad numbers, or a person whose floor
// position is outside the room or within `clearance_m` of a furniture
// footprint (Scene::obstacles): it would stand inside furniture.
Status StageFrames(const std::vector<std::vector<StagedPerson>>& frames, double fps, double clearance_m,
                   GroupPlan* plan, const std::vector<int>& numbers = {});

// Facing direction (yaw) of a person at floor point `from` looking towards `to`.
double YawTowards(const Eigen::Vector2d& from, const Eigen::Vector2d& to);

}  // namespace orpose::synth
