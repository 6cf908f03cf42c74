// The tiny rendered dataset the training tests learn from.
#pragma once

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "datasets/generator.h"
#include "datasets/synth_config.h"
#include "tests/pipeline/fixtures.h"

namespace orpose::testing_stages {

// Two single-camera recordings (day1 to train, day2 held out) of 1-2 staff,
// generated once per test process under FreshDir(`name`); returns the
// dataset root.
inline std::string MakeTinyTrainDataset(const std::string& name) {
  static const std::string root = [&name] {
    const std::string dir = FreshDir(name);
    const std::string cfg = dir + "/synth.yaml";
    std::ofstream(cfg) << "name: tiny\nseed: 3\nscene: {kind: ct}\n"
                          "cameras: {layout: ceiling, num_cameras: 1}\n"
                          "timeline: {groups: 2, duration_s: 300, annotated_frames: 14, negative_frames: 6}\n"
                          "people: {min_people: 1, max_people: 2, empty_start_s: 30, empty_end_s: 30}\n";
    synth::SynthOptions o;
    Status st = synth::LoadSynthConfig(cfg, &o);
    EXPECT_TRUE(st.ok()) << st.message();
    synth::GenerateSummary summary;
    st = synth::GenerateDataset(o, dir + "/data", &summary);
    EXPECT_TRUE(st.ok()) << st.message();
    return dir + "/data";
  }();
  return root;
}

}  // namespace orpose::testing_stages
