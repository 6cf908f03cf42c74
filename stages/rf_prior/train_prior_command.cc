#include "stages/rf_prior/train_prior_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "stages/rf_prior/train_prior.h"

namespace orpose::rfprior {
namespace {

struct Flags {
  std::string config;
  std::vector<std::string> sets;
  int threads = -1;
};

int Run(const Flags& f, const StageRegistry& registry) {
  TrainPriorOptions o;
  Status st = LoadTrainPriorOptions(f.config, f.sets, &o);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train prior: %s\n", st.message().c_str());
    return kExitUsage;
  }
  if (f.threads >= 0) o.threads = f.threads;
  TrainPriorReport report;
  st = TrainPrior(o, registry, &report);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train prior: %s\n", st.message().c_str());
    return kExitFailure;
  }
  std::printf("model: %s\neval: %s\n", report.model.c_str(), report.eval_json.c_str());
  if (!report.plot.empty()) std::printf("plot: %s\nheld-out results: %s\n", report.plot.c_str(), report.heldout_results.c_str());
  return kExitOk;
}

}  // namespace

CLI::App* AddTrainPriorSubcommand(CLI::App* train, const CliEnv& env, std::function<int()>* action) {
  auto f = std::make_shared<Flags>();
  CLI::App* prior = train->add_subcommand(
      "prior", "learn the RF prior that flags spurious skeletons (auto-context random forests, §6.2.3, Fig. 6.6a)");
  prior->add_option("config", f->config, "training config (YAML; see configs/prior/)")->required();
  prior->add_option("--set", f->sets, "override a config key: key.path=value (repeatable)");
  prior->add_option("--threads", f->threads, "pipeline worker threads (results do not depend on them)");
  const StageRegistry* registry = env.registry;
  *action = [f, registry] { return Run(*f, *registry); };
  return prior;
}

}  // namespace orpose::rfprior
