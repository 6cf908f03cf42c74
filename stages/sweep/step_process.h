// Running one sweep step: argv straight to posix_spawn (no shell), in a given
// working directory, stdout and stderr streamed to log files (a long step can
// print as much as it likes; pipeline/subprocess.h keeps output in memory and
// runs in the caller's directory, which suits sbatch, not sweeps).
#pragma once

#include <string>
#include <vector>

#include "io/status.h"

namespace orpose::sweep {

struct StepResult {
  int exit_code = -1;  // -1: killed by a signal
  int signal = 0;
  double wall_s = 0;
};

// Runs argv[0] (a path, or a name searched in PATH) in `cwd`; stdin is
// /dev/null. An error means it could not start (the message says why).
Status RunStep(const std::vector<std::string>& argv, const std::string& cwd, const std::string& stdout_path,
               const std::string& stderr_path, StepResult* result);

// The last `max_lines` lines (at most `max_bytes`) of a file, for reports.
std::string FileTail(const std::string& path, int max_lines = 20, size_t max_bytes = 4000);

}  // namespace orpose::sweep
