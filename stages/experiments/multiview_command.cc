#include "stages/experiments/multiview_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "stages/experiments/multiview.h"

namespace orpose::experiments {
namespace {

struct Flags {
  std::string config;
  std::vector<std::string> sets;
};

int RunCommand(const Flags& f, const CliEnv& env) {
  MultiviewExperimentOptions o;
  Status st = LoadMultiviewExperimentOptions(f.config, f.sets, &o);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose experiment multiview: %s\n", st.message().c_str());
    return kExitUsage;
  }
  st = RunMultiviewExperiment(o, *env.registry);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose experiment multiview: %s\n", st.message().c_str());
    return kExitFailure;
  }
  std::fprintf(stderr, "orpose experiment multiview: wrote %s/multiview.{md,csv,json}, fig-6-6a.png, fig-6-6b.png%s\n",
               o.out.c_str(), o.results.empty() ? "" : (" (copied to " + o.results + ")").c_str());
  return kExitOk;
}

}  // namespace

CommandSpec MultiviewCommand() {
  return {"multiview",
          "thesis §6.3 by cross-validation: Table 6.2 (3D error by supporting views, initial / refined / "
          "w/o Φdepth), Fig. 6.6a (RF prior accuracy by layer, flip), Fig. 6.6b (3D detection PR, prior)",
          [](CLI::App* sub, const CliEnv& env) -> std::function<int()> {
            auto f = std::make_shared<Flags>();
            sub->add_option("config", f->config, "experiment config (YAML; configs/experiments/multiview-mv-ct.yaml)")
                ->required();
            sub->add_option("--set", f->sets, "override a config key: key.path=value (repeatable)");
            return [f, env] { return RunCommand(*f, env); };
          }};
}

}  // namespace orpose::experiments
