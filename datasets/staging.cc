#include "datasets/staging.h"

#include <cmath>
#include <set>

namespace orpose::synth {
namespace {

// Distance from a floor point to an axis-aligned footprint (0 inside).
double DistanceToFootprint(const Eigen::Vector2d& p, const Footprint& f) {
  const double dx = std::max({f.min.x() - p.x(), 0.0, p.x() - f.max.x()});
  const double dy = std::max({f.min.y() - p.y(), 0.0, p.y() - f.max.y()});
  return std::hypot(dx, dy);
}

std::string Where(size_t frame, const StagedPerson& person) {
  return "staged frame " + std::to_string(frame) + ", person id " + std::to_string(person.id);
}

}  // namespace

double YawTowards(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  return std::atan2(d.y(), d.x());
}

Status StageFrames(const std::vector<std::vector<StagedPerson>>& frames, double fps, double clearance_m,
                   GroupPlan* plan, const std::vector<int>& numbers) {
  if (!(fps > 0)) return Status::Error("staged frames: fps must be > 0");
  if (!numbers.empty()) {
    if (numbers.size() != frames.size()) return Status::Error("staged frames: one frame number per frame");
    const std::set<int> distinct(numbers.begin(), numbers.end());
    if (distinct.size() != numbers.size() || *distinct.begin() < 0)
      return Status::Error("staged frames: frame numbers must be distinct and >= 0");
  }
  const SceneOptions& room = plan->scene.options;
  std::vector<std::vector<PlacedPerson>> placed(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    std::set<int> ids;
    for (size_t k = 0; k < frames[f].size(); ++k) {
      const StagedPerson& s = frames[f][k];
      if (!ids.insert(s.id).second) return Status::Error(Where(f, s) + ": duplicate person id " + std::to_string(s.id));
      const Eigen::Vector2d xy = s.pose.root;
      if (std::abs(xy.x()) > room.room_x / 2 - clearance_m || std::abs(xy.y()) > room.room_y / 2 - clearance_m)
        return Status::Error(Where(f, s) + ": floor position outside the room (or within clearance of a wall)");
      for (const Footprint& o : plan->scene.obstacles) {
        if (DistanceToFootprint(xy, o) < clearance_m)
          return Status::Error(Where(f, s) + ": floor position (" + std::to_string(xy.x()) + ", " +
                               std::to_string(xy.y()) + ") within " + std::to_string(clearance_m) +
                               " m of furniture");
      }
      PoseParams pose = s.pose;
      ApplyJointLimits(&pose);
      PlacedPerson pp;
      pp.id = s.id;
      pp.shape = s.shape;
      pp.joints = ForwardKinematics(s.shape, pose);
      placed[f].push_back(pp);
    }
  }
  plan->tracks.clear();
  plan->frames.clear();
  plan->times.clear();
  plan->negative.clear();
  for (size_t f = 0; f < frames.size(); ++f) {
    const int number = numbers.empty() ? static_cast<int>(f) : numbers[f];
    plan->frames.push_back(number);
    plan->times.push_back(number / fps);
    plan->negative.push_back(frames[f].empty() ? 1 : 0);
  }
  plan->fixed_people = std::move(placed);
  return Status::Ok();
}

}  // namespace orpose::synth
