// The `orpose sweep` subcommand: thin — load, plan, run, summarise.
#include "stages/sweep/sweep_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "pipeline/interrupt.h"
#include "pipeline/subprocess.h"
#include "stages/sweep/step_process.h"
#include "stages/sweep/sweep_runner.h"
#include "stages/sweep/sweep_summary.h"

namespace orpose::sweep {
namespace {

struct SweepFlags {
  std::string config;
  std::vector<std::string> sets, only;
  int parallel = 0;
  bool dry_run = false, force = false;
};

int Usage(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return kExitUsage;
}

// Failed and blocked units, with the tail of the failed step's stderr.
void ReportFailures(const SweepPlan& plan, const SweepReport& report) {
  for (size_t u = 0; u < plan.units.size(); ++u) {
    const UnitResult& r = report.units[u];
    if (r.outcome != UnitOutcome::kFailed && r.outcome != UnitOutcome::kBlocked) continue;
    std::fprintf(stderr, "%s %s: %s\n", r.outcome == UnitOutcome::kFailed ? "FAILED" : "BLOCKED",
                 plan.units[u].id.c_str(), r.message.c_str());
    FailedRecord f;
    if (r.outcome != UnitOutcome::kFailed || !ReadFailed(plan.units[u].dir, &f) || f.stderr_tail.empty()) continue;
    std::string tail = FileTail(f.log, 5);
    for (size_t p = 0; (p = tail.find('\n', p)) != std::string::npos; p += 5) tail.replace(p, 1, "\n  | ");
    std::fprintf(stderr, "  | %s\n  log: %s\n", tail.c_str(), f.log.c_str());
  }
}

int RunSweepCommand(const SweepFlags& f) {
  SweepConfig cfg;
  Status st = LoadSweepConfig(f.config, f.sets, &cfg);
  if (!st.ok()) return Usage(st.message());
  SweepPlan plan;
  st = MakePlan(cfg, &plan);
  if (!st.ok()) return Usage(st.message());
  std::vector<bool> selected;
  st = SelectCells(plan, f.only, &selected);
  if (!st.ok()) return Usage(st.message());
  if (f.dry_run) {
    std::printf("%s", DescribePlan(cfg, plan, NeededUnits(plan, selected), SelfExecutable()).c_str());
    return kExitOk;
  }
  SweepRunOptions opt;
  opt.parallel = f.parallel;
  opt.only = f.only;
  opt.force = f.force;
  SweepReport report;
  InstallInterruptHandler();
  std::printf("sweep '%s': %zu cells x %zu folds, %d at once; units in %s\n", cfg.name.c_str(), plan.cells.size(),
              plan.folds.size(), f.parallel > 0 ? f.parallel : cfg.parallel, cfg.workdir.c_str());
  std::fflush(stdout);
  st = RunSweep(cfg, plan, opt, &report);
  if (!st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.message().c_str());
    return kExitFailure;
  }
  const SweepSummary summary = Summarize(cfg, plan, report.done);
  std::printf("\n%s", eval::FormatText({summary.tables[0]}).c_str());
  if (summary.tables.size() > 2) std::printf("\n%s", eval::FormatText({summary.tables[2]}).c_str());
  st = WriteSummary(cfg, summary);
  if (!st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.message().c_str());
    return kExitFailure;
  }
  std::printf("wrote %s/summary.{md,csv,json} (and summary.png for a two-parameter grid)\n", cfg.workdir.c_str());
  std::printf("units: %d ran, %d cached, %d re-read, %d failed, %d blocked, %d interrupted\n",
              report.Count(UnitOutcome::kRan), report.Count(UnitOutcome::kCached), report.Count(UnitOutcome::kReread),
              report.Count(UnitOutcome::kFailed), report.Count(UnitOutcome::kBlocked),
              report.Count(UnitOutcome::kInterrupted));
  ReportFailures(plan, report);
  int other_version = 0;
  for (const auto& d : report.done) other_version += d && !d->orpose.empty() && d->orpose != VersionString();
  if (other_version > 0) {
    std::fprintf(stderr, "note: %d done units were run by another orpose build than %s; --force recomputes them\n",
                 other_version, VersionString().c_str());
  }
  if (Interrupted() || report.Count(UnitOutcome::kInterrupted) > 0) {
    std::fprintf(stderr, "interrupted: finished units are kept; run again to resume\n");
    return 130;
  }
  return report.ok() ? kExitOk : kExitFailure;
}

std::function<int()> SetupSweep(CLI::App* sub, const CliEnv&) {
  auto f = std::make_shared<SweepFlags>();
  sub->add_option("config", f->config, "sweep config (YAML, configs/sweeps/*.yaml)")->required()->check(CLI::ExistingFile);
  sub->add_option("--set", f->sets, "override a value of the sweep config: key.path=value (YAML), repeatable");
  sub->add_flag("--dry-run", f->dry_run, "list the units, their state and their commands; run nothing");
  sub->add_option("--only", f->only, "run only these cells: a cell's slug or label, or a value's label (every cell with it); repeatable");
  sub->add_option("--parallel", f->parallel, "units at once (default: the config's parallel)")->check(CLI::Range(1, 1024));
  sub->add_flag("--force", f->force, "re-run every selected unit even when it is done");
  return [f] { return RunSweepCommand(*f); };
}

}  // namespace

void AddSweepCommands(CommandTable* table) {
  table->Add({"sweep", "cross-validation sweep: folds x parameter grid through orpose commands, one summary table",
              SetupSweep});
}

}  // namespace orpose::sweep
