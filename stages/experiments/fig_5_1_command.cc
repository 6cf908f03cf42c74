#include "stages/experiments/fig_5_1_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "stages/experiments/fig_5_1.h"

namespace orpose::experiments {
namespace {

int RunCommand(const Fig51Options& o) {
  std::string why;
  if (!o.Check(&why)) {
    std::fprintf(stderr, "orpose experiment fig-5-1: %s\n", why.c_str());
    return kExitUsage;
  }
  Fig51Result r;
  const Status st = RunFig51(o, &r);
  if (!st.ok()) {
    std::fprintf(stderr, "orpose experiment fig-5-1: %s\n", st.message().c_str());
    return kExitFailure;
  }
  std::fputs(Fig51Table(o, r).c_str(), stdout);  // stdout carries the table (pipeline/cli.cc)
  if (o.out.empty()) {
    std::fprintf(stderr, "orpose experiment fig-5-1: %zu frames (no --out: nothing written)\n", r.frames.size());
  } else {
    std::fprintf(stderr, "orpose experiment fig-5-1: %zu frames, wrote %s/fig-5-1.{md,csv} and fig-5-1-frame*.png\n",
                 r.frames.size(), o.out.c_str());
  }
  return kExitOk;
}

}  // namespace

CommandSpec Fig51Command() {
  return {"fig-5-1",
          "thesis Fig. 5.1: two people close in 2D but apart in depth, psi2D vs psi3D^4 on rendered frames "
          "(mixed joints, PCK by depth gap)",
          [](CLI::App* sub, const CliEnv&) -> std::function<int()> {
            auto o = std::make_shared<Fig51Options>();
            sub->add_option("--out", o->out, "output folder (fig-5-1.md, .csv, pictures; \"\" = none)")
                ->capture_default_str();
            sub->add_option("--seed", o->seed, "room, shapes and poses")->capture_default_str();
            sub->add_option("--gaps", o->gaps_m, "back person's extra distance along the viewing direction (m)")
                ->capture_default_str();
            sub->add_option("--offsets", o->offsets_m, "back person's sideways shift (m)")->capture_default_str();
            sub->add_option("--variants", o->variants, "pose and shape draws per (gap, offset)")->capture_default_str();
            sub->add_option("--front-distance", o->front_distance_m, "front person's floor distance from the camera (m)")
                ->capture_default_str();
            sub->add_option("--camera-height", o->camera_height_m, "camera mount height (m)")->capture_default_str();
            sub->add_option("--length-weight", o->length_weight, "psi3D^4's |d3D| weight (1/m)")->capture_default_str();
            sub->add_option("--figure-frames", o->figure_frames, "frames drawn")->capture_default_str();
            return [o] { return RunCommand(*o); };
          }};
}

}  // namespace orpose::experiments
