#include "stages/temporal/sequence_truth.h"

#include <cmath>
#include <unordered_map>

#include "stages/fusion/fusion_stage.h"

namespace orpose::temporal {
namespace {

// "10010000017_10020000017" -> {10010000017, 10020000017}; empty when a part is not a number.
std::vector<int64_t> SplitIds(const std::string& id) {
  std::vector<int64_t> out;
  size_t begin = 0;
  while (begin <= id.size()) {
    const size_t end = std::min(id.find('_', begin), id.size());
    const std::string part = id.substr(begin, end - begin);
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return {};
    out.push_back(std::stoll(part));
    begin = end + 1;
  }
  return out;
}

}  // namespace

int SequenceTruth::num_annotated_frames() const {
  int n = 0;
  for (const auto& f : frames) n += f.empty() ? 0 : 1;
  return n;
}

Status SequenceTruthFromMvor(const MvorAnnotations& mvor, const std::string& path, const Recording& rec, int day,
                             SequenceTruth* out) {
  const CameraCalibration* cam1 = rec.calibration().Find("cam1");
  if (!cam1) {
    return Status::Error("'" + path + "': its 3D keypoints are in camera cam1's frame, but recording '" + rec.dir() +
                         "' has no camera named cam1");
  }
  // Recording camera index of every camera number N (camera "camN").
  std::map<int, int> camera_of_number;
  for (int c = 0; c < rec.num_cameras(); ++c) {
    const std::string& name = rec.calibration().cameras[c].name;
    if (name.size() > 3 && name.compare(0, 3, "cam") == 0 &&
        name.find_first_not_of("0123456789", 3) == std::string::npos) {
      camera_of_number[std::stoi(name.substr(3))] = c;
    }
  }
  std::unordered_map<std::string, std::vector<const MvorPerson3D*>> by_frame;
  for (const MvorPerson3D& p : mvor.persons3d) by_frame[p.multiview_id].push_back(&p);

  SequenceTruth t;
  t.annotations_path = path;
  t.num_cameras = rec.num_cameras();
  t.frames.resize(rec.num_groups());
  for (int g = 0; g < rec.num_groups(); ++g) {
    const std::string id = MultiviewFrameId(rec, g, day);
    auto it = by_frame.find(id);
    if (it == by_frame.end()) continue;
    const std::vector<int64_t> image_ids = SplitIds(id);
    for (const MvorPerson3D* p : it->second) {
      TruthPerson person;
      for (int j = 0; j < kNumJoints; ++j) {
        if (p->joints[j].v > 0) person.room[j] = cam1->CameraToRoom(p->joints[j].position);
      }
      person.views.assign(rec.num_cameras(), {});
      for (int64_t image : image_ids) {
        MvorImageId decoded;
        if (!DecodeMvorImageId(image, &decoded)) continue;
        auto cam = camera_of_number.find(decoded.camera);
        if (cam == camera_of_number.end()) continue;
        for (int k : mvor.PersonsInImage(image)) {
          const MvorPerson2D& p2 = mvor.persons2d[k];
          if (p2.person_id == p->person_id && !p2.only_bbox) person.views[cam->second] = p2.keypoints;
        }
      }
      // The first of duplicate (frame, person) pairs wins (MVOR has a few, io/mvor_annotations.h).
      t.frames[g].emplace(p->person_id, std::move(person));
    }
  }
  *out = std::move(t);
  return Status::Ok();
}

std::vector<PersonEndpoints> EndpointsFromTruth(const SequenceTruth& truth, int first, int last) {
  std::vector<PersonEndpoints> people;
  if (first < 0 || last < first || last >= static_cast<int>(truth.frames.size())) return people;
  auto annotated = [](const Pose3& pose) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (HasJoint(pose, j)) return true;
    }
    return false;
  };
  for (const auto& [id, person] : truth.frames[first]) {
    if (!annotated(person.room)) continue;
    PersonEndpoints p;
    p.id = id;
    p.source = "annotation";
    p.first = person.room;
    auto it = truth.frames[last].find(id);
    p.fixed_last = last > first && it != truth.frames[last].end() && annotated(it->second.room);
    if (p.fixed_last) p.last = it->second.room;
    people.push_back(p);
  }
  return people;
}

Status ReadSequenceTruth(const std::string& path, const Recording& rec, int day, SequenceTruth* out) {
  MvorAnnotations mvor;
  ORPOSE_RETURN_IF_ERROR(ReadMvorAnnotations(path, &mvor));
  return SequenceTruthFromMvor(mvor, path, rec, day, out);
}

}  // namespace orpose::temporal
