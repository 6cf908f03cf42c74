#include "stages/temporal/track_metrics.h"

#include <cmath>

namespace orpose::temporal {

MeanStd Summarise(const std::vector<double>& v) {
  MeanStd s;
  s.n = static_cast<int64_t>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  double sq = 0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / v.size());
  return s;
}

std::vector<double> PartErrors::All() const {
  std::vector<double> all;
  for (const auto& p : part) all.insert(all.end(), p.begin(), p.end());
  return all;
}

void PartErrors::Append(const PartErrors& other) {
  for (int j = 0; j < kNumJoints; ++j) part[j].insert(part[j].end(), other.part[j].begin(), other.part[j].end());
}

PartErrors TrackErrors(const std::vector<Pose3>& track, const SequenceTruth& truth, int person_id, bool fixed_first,
                       bool fixed_last, const std::vector<int>& parts) {
  PartErrors e;
  const int n = static_cast<int>(std::min(track.size(), truth.frames.size()));
  std::vector<int> joints = parts;
  if (joints.empty()) {
    for (int j = 0; j < kNumJoints; ++j) joints.push_back(j);
  }
  for (int g = 0; g < n; ++g) {
    if ((g == 0 && fixed_first) || (g == n - 1 && fixed_last)) continue;
    auto it = truth.frames[g].find(person_id);
    if (it == truth.frames[g].end()) continue;
    for (int j : joints) {
      if (!HasJoint(it->second.room, j) || !HasJoint(track[g], j)) continue;
      e.part[j].push_back((track[g][j] - it->second.room[j]).norm());
    }
  }
  return e;
}

Misdetection MisdetectionRates(const std::vector<std::vector<Blob>>& blobs, const SequenceTruth& truth,
                               double distance_m) {
  Misdetection m;
  std::array<int64_t, kNumJoints> total{}, missed{};
  const size_t groups = std::min(truth.frames.size(), blobs.size() / kNumJoints);
  for (size_t g = 0; g < groups; ++g) {
    for (const auto& [id, person] : truth.frames[g]) {
      for (int j = 0; j < kNumJoints; ++j) {
        if (!HasJoint(person.room, j)) continue;
        ++total[j];
        bool found = false;
        for (const Blob& b : blobs[g * kNumJoints + j]) {
          if ((b.centroid - person.room[j]).norm() < distance_m) found = true;
        }
        missed[j] += found ? 0 : 1;
      }
    }
  }
  int64_t t = 0, mi = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    m.part[j] = total[j] ? double(missed[j]) / total[j] : 0;
    t += total[j];
    mi += missed[j];
  }
  m.all = t ? double(mi) / t : 0;
  return m;
}

}  // namespace orpose::temporal
