#include "stages/train/train_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "stages/train/trainer.h"

namespace orpose::train {
namespace {

struct Flags {
  std::string config;
  std::vector<std::string> sets;
  int threads = 0;
  bool fresh = false;
};

int RunParts(const Flags& f) {
  TrainPartsOptions o;
  Status st = LoadTrainPartsOptions(f.config, f.sets, &o);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train parts: %s\n", st.message().c_str());
    return kExitUsage;
  }
  if (f.threads > 0) o.threads = f.threads;
  if (f.fresh) std::filesystem::remove_all(o.workdir);
  st = TrainParts(o);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train parts: %s\n", st.message().c_str());
    return kExitFailure;
  }
  return kExitOk;
}

std::function<int()> SetupTrain(CLI::App* sub, const CliEnv&) {
  sub->require_subcommand(1);
  auto f = std::make_shared<Flags>();
  CLI::App* parts = sub->add_subcommand(
      "parts", "learn a 3DPS model (mixtures, structured SVM with hard negatives; §5.2.5, Yang & Ramanan 2013)");
  parts->add_option("config", f->config, "training config (YAML; see configs/train/)")->required();
  parts->add_option("--set", f->sets, "override a config key: key.path=value (repeatable)");
  parts->add_option("--threads", f->threads, "worker threads (results do not depend on them)");
  parts->add_flag("--fresh", f->fresh, "discard the resumable state in the workdir and start over");
  return [f] { return RunParts(*f); };
}

}  // namespace

void AddTrainCommands(CommandTable* table) {
  table->Add({"train", "learn models: `train parts` (3DPS part templates and deformations)", SetupTrain});
}

}  // namespace orpose::train
