// Shared by the mv_refine_* tests: the synthetic demo scene
// (stages/mv_refine/synthetic_scene.h: configs/synth/demo.yaml, 3 ceiling
// views, 3 annotated frames with 3-4 people), generated once per test
// process. Its SyntheticScoreMaps are the one stand-in for a trained part
// model in these tests.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "stages/mv_refine/synthetic_scene.h"

namespace orpose::mvtest {

using SynthScene = mvrefine::SyntheticScene;
using GtPerson = mvrefine::SceneSkeleton;
using mvrefine::SyntheticScoreMaps;

// The scene, generated on first use and removed at exit.
inline const SynthScene& Demo() {
  struct Holder {
    SynthScene scene;
    ~Holder() { std::filesystem::remove_all(scene.root); }
  };
  static std::unique_ptr<Holder> h;
  if (!h) {
    h = std::make_unique<Holder>();
    const std::string root =
        (std::filesystem::temp_directory_path() / ("orpose_mvrefine_demo_" + std::to_string(::getpid()))).string();
    const Status st =
        mvrefine::MakeSyntheticScene(std::string(ORPOSE_SOURCE_DIR) + "/configs/synth/demo.yaml", root, &h->scene);
    EXPECT_TRUE(st.ok()) << st.message();
    h->scene.root = root;
  }
  return h->scene;
}

}  // namespace orpose::mvtest
