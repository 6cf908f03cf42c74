#include "stages/temporal/experiment_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "stages/temporal/temporal_experiments.h"

namespace orpose::temporal {
namespace {

struct Flags {
  std::string config;
  std::vector<std::string> sets;
  std::vector<std::string> detectors;
};

int RunTemporal(const Flags& f, const CliEnv& env) {
  TemporalExperimentOptions o;
  Status st = LoadTemporalExperimentOptions(f.config, f.sets, &o);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose experiment temporal: %s\n", st.message().c_str());
    return kExitUsage;
  }
  st = RunTemporalExperiments(o, *env.registry);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose experiment temporal: %s\n", st.message().c_str());
    return kExitFailure;
  }
  std::fprintf(stderr, "orpose experiment temporal: wrote %s/temporal-ch4.{md,csv,json} and fig-4-*.png\n",
               o.out.c_str());
  return kExitOk;
}

std::function<int()> SetupExperiment(CLI::App* sub, const CliEnv& env) {
  sub->require_subcommand(1);
  auto f = std::make_shared<Flags>();
  CLI::App* temporal = sub->add_subcommand(
      "temporal", "thesis ch. 4 experiments: Table 4.1, Fig. 4.4-4.6, Table 4.2 on sequences with ground truth");
  temporal->add_option("config", f->config, "experiment config (YAML; configs/experiments/temporal-ch4.yaml)")
      ->required();
  temporal->add_option("--set", f->sets, "override a config key: key.path=value (repeatable)");
  return [f, env] { return RunTemporal(*f, env); };
}

}  // namespace

void AddExperimentCommands(CommandTable* table) {
  table->Add({"experiment", "reproduce the thesis's experiments: `experiment temporal` (ch. 4)", SetupExperiment});
}

}  // namespace orpose::temporal
