// Placeholders in sweep steps and metric file names: "{name}" is replaced by
// the unit's value, "{{" and "}}" are literal braces. Which names a step may
// use depends on who runs it (sweep_config.h StepScope):
//
//   sweep: {workdir} {shared_dir} {config_dir}
//   fold:  those, and {fold} (its name: the held-out group, or foldK for kfold),
//          {test_groups} {train_groups} (comma lists), {fold_dir}
//   cell:  those, and {cell} (the cell's slug), {cell_dir}, {value:NAME} (the
//          cell's value of grid parameter NAME: scalar text, list items joined
//          by commas, a variant's label) and {sets}: the cell's `--set KEY=VALUE`
//          pairs spliced in as separate arguments (it must be a whole argument).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "io/status.h"
#include "stages/sweep/sweep_config.h"

namespace orpose::sweep {

struct Token {
  bool placeholder = false;
  std::string text;  // literal text, or the placeholder's name ("fold", "value:alpha")
};

// Splits `s` into literals and placeholders; an unmatched brace is an error.
Status Tokenize(const std::string& s, std::vector<Token>* out);

// Checks an argument of a step of `scope`: known names, allowed in that scope,
// {value:NAME} naming a grid parameter, {sets} alone. Errors name arg.loc.
Status CheckArg(const StepArg& arg, StepScope scope, const std::vector<std::string>& params);

// Values for one unit: name -> text ("value:alpha" keys for grid values).
using Vars = std::map<std::string, std::string>;

// Expands `s`: appends one argument, or, for "{sets}", the `sets` arguments.
// A name missing from `vars` is a programmer error (CheckArg ran first).
void Expand(const std::string& s, const Vars& vars, const std::vector<std::string>& sets,
            std::vector<std::string>* out);
std::string ExpandOne(const std::string& s, const Vars& vars);

}  // namespace orpose::sweep
