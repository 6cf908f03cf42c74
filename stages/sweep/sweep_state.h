// What a unit's folder says about it. done.json is written atomically as the
// last act of a unit that succeeded; it records the digest of the steps it ran
// and the metric values read afterwards, so a re-run reuses it only when
// nothing it depends on changed (never "the folder exists"). failed.json
// records why a unit failed (the step, its exit status, the tail of its
// stderr); both are removed before a unit runs again.
//
//   done.json:   {"unit", "digest", "metrics_digest", "metrics": {name: value|null},
//                 "commands": [[argv...]], "wall_s", "finished", "orpose": version}
//   failed.json: {"unit", "digest", "step", "command", "exit_code", "signal",
//                 "message", "stderr_tail", "log", "finished"}
#pragma once

#include <map>
#include <string>
#include <vector>

#include "io/status.h"
#include "stages/sweep/sweep_plan.h"

namespace orpose::sweep {

struct DoneRecord {
  std::string digest, metrics_digest;
  std::map<std::string, double> metrics;  // NaN = undefined (null in JSON)
  double wall_s = 0;
  std::string finished;
  std::string orpose;  // VersionString() of the sweep that ran it (provenance; not in the digest)
};

struct FailedRecord {
  int step = -1;                   // index into SweepConfig::steps; -1: not a step (metrics, setup)
  std::vector<std::string> command;
  int exit_code = -1;              // -1: killed by a signal or could not start
  int signal = 0;
  std::string message;             // one line
  std::string stderr_tail;
  std::string log;                 // the step's stderr log
};

enum class UnitState { kDone, kStale, kMetricsStale, kFailed, kMissing };
const char* UnitStateName(UnitState s);

// Reads `dir`/done.json; false when absent or unreadable.
bool ReadDone(const std::string& dir, DoneRecord* out);
bool ReadFailed(const std::string& dir, FailedRecord* out);
Status WriteDone(const Unit& unit, const DoneRecord& rec);
Status WriteFailed(const Unit& unit, const FailedRecord& rec);
// Removes done.json and failed.json (before a unit runs again).
void ClearState(const std::string& dir);

// Done (digests match), stale (steps changed), metrics stale (only the metric
// specs changed), failed (failed.json, no valid done.json) or missing.
UnitState InspectUnit(const Unit& unit, DoneRecord* done = nullptr);

}  // namespace orpose::sweep
