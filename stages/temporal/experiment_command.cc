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

std::function<int()> SetupExperiment(CLI::App* sub, const CliEnv& env, const std::vector<CommandSpec>& more) {
  sub->require_subcommand(1);
  auto f = std::make_shared<Flags>();
  // The action of whichever experiment subcommand was parsed.
  auto chosen = std::make_shared<std::function<int()>>();
  CLI::App* temporal = sub->add_subcommand(
      "temporal", "thesis ch. 4 experiments: Table 4.1, Fig. 4.4-4.6, Table 4.2 on sequences with ground truth");
  temporal->add_option("config", f->config, "experiment config (YAML; configs/experiments/temporal-ch4.yaml)")
      ->required();
  temporal->add_option("--set", f->sets, "override a config key: key.path=value (repeatable)");
  temporal->callback([chosen, f, env] { *chosen = [f, env] { return RunTemporal(*f, env); }; });
  for (const CommandSpec& spec : more) {
    CLI::App* other = sub->add_subcommand(spec.name, spec.summary);
    auto run = spec.setup(other, env);
    other->callback([chosen, run] { *chosen = run; });
  }
  return [chosen] { return *chosen ? (*chosen)() : kExitUsage; };
}

}  // namespace

void AddExperimentCommands(CommandTable* table, std::vector<CommandSpec> more) {
  std::string summary = "reproduce the thesis's experiments: `experiment temporal` (ch. 4)";
  for (const CommandSpec& spec : more) summary += ", `experiment " + spec.name + "`";
  table->Add({"experiment", summary, [more](CLI::App* sub, const CliEnv& env) {
                return SetupExperiment(sub, env, more);
              }});
}

}  // namespace orpose::temporal
