#include "stages/train/train_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "io/config_node.h"
#include "stages/mv_refine/train_calibration_command.h"
#include "stages/rf_prior/train_prior_command.h"
#include "stages/train/eval_only.h"
#include "stages/train/trainer.h"

namespace orpose::train {
namespace {

struct Flags {
  std::string config;
  std::vector<std::string> sets;
  int threads = 0;
  bool fresh = false;
  bool eval_only = false;  // evaluate the existing model (eval_only.h), train nothing
  std::string eval_out;
};

// Whether features.model_height_px is set in CONFIG or by a --set (eval_only.h: kept, not derived).
bool ModelHeightGiven(const Flags& f) {
  for (const std::string& s : f.sets) {
    if (s.rfind("features.model_height_px=", 0) == 0) return true;
  }
  ConfigNode root;
  if (!LoadConfigFile(f.config, &root).ok()) return false;
  const ConfigNode* features = root.Find("features");
  return features && features->Find("model_height_px");
}

int RunEvalOnly(const Flags& f, const TrainPartsOptions& o) {
  EvalOnlyOptions e;
  e.out_path = f.eval_out;
  e.model_height_given = ModelHeightGiven(f);
  nlohmann::json eval;
  std::string path;
  const Status st = EvaluateOnly(o, e, &eval, &path);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train parts --eval-only: %s\n", st.message().c_str());
    return kExitFailure;
  }
  std::printf("%s: %s pyramid\n%s", o.output.c_str(), o.features.pyramid.c_str(), HeldOutTable(eval).c_str());
  std::printf("wrote %s\n", path.c_str());
  return kExitOk;
}

int RunParts(const Flags& f) {
  TrainPartsOptions o;
  Status st = LoadTrainPartsOptions(f.config, f.sets, &o);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train parts: %s\n", st.message().c_str());
    return kExitUsage;
  }
  if (f.threads > 0) o.threads = f.threads;
  if (f.eval_only && f.fresh) {
    std::fprintf(stderr, "orpose train parts: --fresh discards training state; it has no place with --eval-only\n");
    return kExitUsage;
  }
  if (f.eval_only) return RunEvalOnly(f, o);
  if (!f.eval_out.empty()) {
    std::fprintf(stderr, "orpose train parts: --eval-out needs --eval-only\n");
    return kExitUsage;
  }
  std::string why;
  if (!o.CheckForTraining(&why)) {
    std::fprintf(stderr, "orpose train parts: %s: %s\n", f.config.c_str(), why.c_str());
    return kExitUsage;
  }
  if (f.fresh) std::filesystem::remove_all(o.workdir);
  st = TrainParts(o);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose train parts: %s\n", st.message().c_str());
    return kExitFailure;
  }
  return kExitOk;
}

std::function<int()> SetupTrain(CLI::App* sub, const CliEnv& env) {
  sub->require_subcommand(1);
  auto f = std::make_shared<Flags>();
  CLI::App* parts = sub->add_subcommand(
      "parts", "learn a 3DPS model (mixtures, structured SVM with hard negatives; §5.2.5, Yang & Ramanan 2013)");
  parts->add_option("config", f->config, "training config (YAML; see configs/train/)")->required();
  parts->add_option("--set", f->sets, "override a config key: key.path=value (repeatable)");
  parts->add_option("--threads", f->threads, "worker threads (results do not depend on them)");
  parts->add_flag("--fresh", f->fresh, "discard the resumable state in the workdir and start over");
  parts->add_flag("--eval-only", f->eval_only,
                  "train nothing: evaluate the existing model (output) on the held-out recordings with the "
                  "config's options (e.g. --set features.pyramid=depth_guided)");
  parts->add_option("--eval-out", f->eval_out,
                    "with --eval-only: the JSON to write (default <output minus .json>.eval-only.json)");
  // `train prior`: the RF prior of §6.2.3 (stages/rf_prior/train_prior_command.h).
  std::function<int()> prior_action;
  CLI::App* prior = rfprior::AddTrainPriorSubcommand(sub, env, &prior_action);
  // `train calibration`: mv_refine's Platt parameters and part lengths
  // (stages/mv_refine/train_calibration_command.h).
  std::function<int()> calibration_action;
  CLI::App* calibration = mvrefine::AddTrainCalibrationSubcommand(sub, env, &calibration_action);
  return [f, prior, prior_action, calibration, calibration_action] {
    if (calibration->parsed()) return calibration_action();
    return prior->parsed() ? prior_action() : RunParts(*f);
  };
}

}  // namespace

void AddTrainCommands(CommandTable* table) {
  table->Add({"train", "learn models: `train parts` (3DPS part templates and deformations), `train prior` (the RF prior, §6.2.3), "
                "`train calibration` (mv_refine's Platt parameters and part lengths, §6.2.4.2)", SetupTrain});
}

}  // namespace orpose::train
