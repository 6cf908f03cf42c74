// `orpose train parts CONFIG --eval-only`: the held-out evaluation of an
// already trained model (heldout.h) with the config's options as they are
// now, e.g. another feature pyramid (--set features.pyramid=depth_guided),
// without training and without touching what training wrote.
//
// The model is the config's `output`; it must exist (nothing is trained).
// Results go to `<output minus .json>.eval-only.json` (or the path given)
// with the COCO results beside it (`<that minus .json>.results.json`);
// neither may be the model, its .eval.json, .results.json or .train.json.
// The JSON is EvaluateHeldOut's plus "model", "model_hash" and "features"
// (the feature options used, canonical, with "model_height_px_source").
//
// The depth-guided pyramid needs the person height the templates match in
// a level (features.model_height_px, pyramid.h). That is a property of the
// model: its `model_height_px` when the file records it (format version 2),
// else the config's model.model_height_px, the height its positives were
// taken at (training_data.h: a person of reference_height_m at depth Z is
// model_height_px tall in the level of scale model_height_px Z / (fy H)).
// A features.model_height_px given explicitly (config or --set) is kept.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "io/status.h"
#include "stages/train/train_options.h"

namespace orpose::train {

struct EvalOnlyOptions {
  std::string out_path;             // "" = <output minus .json>.eval-only.json
  bool model_height_given = false;  // features.model_height_px was set explicitly: do not derive it
};

// `*out` gets the JSON written; `*written` (optional) its path.
Status EvaluateOnly(TrainPartsOptions options, const EvalOnlyOptions& eval, nlohmann::json* out,
                    std::string* written = nullptr);

// The table `orpose train parts --eval-only` prints: PCK per group (both
// protocols), AP, seconds per frame per step, cells evaluated.
std::string HeldOutTable(const nlohmann::json& eval);

}  // namespace orpose::train
