#include "stages/mv_refine/train_calibration_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>

#include "stages/mv_refine/train_calibration.h"

namespace orpose::mvrefine {
namespace {

struct Flags {
  std::string config;
  std::vector<std::string> sets;
  int threads = -1;
};

int Run(const Flags& f, const StageRegistry& registry) {
  TrainCalibrationOptions o;
  Status st = LoadTrainCalibrationOptions(f.config, f.sets, &o);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train calibration: %s\n", st.message().c_str());
    return kExitUsage;
  }
  if (f.threads >= 0) o.threads = f.threads;
  TrainCalibrationReport report;
  st = TrainCalibration(o, registry, &report);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train calibration: %s: %s\n", f.config.c_str(), st.message().c_str());
    return kExitFailure;
  }
  std::printf("platt: %s (A %.4f, B %.4f; train AUC %.3f", report.platt.c_str(), report.calibration.global.A,
              report.calibration.global.B, report.train_auc);
  if (std::isfinite(report.heldout_auc)) std::printf(", held-out AUC %.3f", report.heldout_auc);
  std::printf(")\nlengths: %s\nreport: %s, %s\n", report.lengths.c_str(), report.report_json.c_str(),
              report.report_md.c_str());
  return kExitOk;
}

}  // namespace

CLI::App* AddTrainCalibrationSubcommand(CLI::App* train, const CliEnv& env, std::function<int()>* action) {
  auto f = std::make_shared<Flags>();
  CLI::App* cal = train->add_subcommand(
      "calibration",
      "fit mv_refine's Platt parameters of the part scores and the mean part lengths (§6.2.4.2, eq. 6.3, 6.5)");
  cal->add_option("config", f->config, "calibration config (YAML; see configs/calibration/)")->required();
  cal->add_option("--set", f->sets, "override a config key: key.path=value (repeatable)");
  cal->add_option("--threads", f->threads, "pipeline worker threads (results do not depend on them)");
  const StageRegistry* registry = env.registry;
  *action = [f, registry] { return Run(*f, *registry); };
  return cal;
}

}  // namespace orpose::mvrefine
