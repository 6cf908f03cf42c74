// Reading a metric from a unit's output: a JSON file (e.g. what
// `orpose eval pck --out BASE` writes as BASE.json) or JSON Lines (e.g. a run
// record's shards.jsonl).
//
// The records are the lines of a JSON Lines file, the items of a top-level
// JSON list (when `where` or `reduce` is given), or the one JSON document. `where` keeps the records whose values
// at the given dotted paths equal the given text; `path` then picks a value in
// each: a JSON pointer ("/tables/0/rows/0/Mean", RFC 6901 escapes) or a dotted
// path ("tables.0.rows.0.Mean"); in either, a segment "key=value" on a list
// picks its first object whose `key` is `value` ("tables.id=pck.rows.0.Mean").
// A value is a number, a boolean (1/0), null (undefined: NaN, shown n/a), or
// an object with a numeric "mean" (a mean ± std cell of stages/eval/tables.h).
// Without `reduce` exactly one record must remain; sum, mean, min, max reduce
// the values of all remaining records, count counts them. With `per`, the
// result is divided by the sum of that path's values over the same records
// (a rate: seconds per view-frame); a zero sum gives NaN.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "io/status.h"
#include "stages/sweep/sweep_config.h"

namespace orpose::sweep {

// The node at `path` in `doc`, or an error naming the segment that failed.
Status ResolveJsonPath(const nlohmann::json& doc, const std::string& path, const nlohmann::json** out);

// Reads metric `m` from `file`. Errors name the file and the metric.
Status ReadMetric(const MetricSpec& m, const std::string& file, double* value);

}  // namespace orpose::sweep
