// The one reader of mv_refine's small calibration files (Platt parameters,
// part lengths): a JSON object with "format" and "version", every error
// naming the file and the field.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "io/status.h"

namespace orpose::mvrefine {

Status ReadFormatJson(const std::string& path, const std::string& format, int version, nlohmann::json* out);

}  // namespace orpose::mvrefine
