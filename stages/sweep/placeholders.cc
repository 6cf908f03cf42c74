#include "stages/sweep/placeholders.h"

#include <algorithm>

namespace orpose::sweep {
namespace {

const std::vector<std::string> kSweepNames = {"workdir", "shared_dir", "config_dir"};
const std::vector<std::string> kFoldNames = {"fold", "test_groups", "train_groups", "fold_dir"};
const std::vector<std::string> kCellNames = {"cell", "cell_dir", "sets"};

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

Status Tokenize(const std::string& s, std::vector<Token>* out) {
  out->clear();
  std::string lit;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if ((c == '{' || c == '}') && i + 1 < s.size() && s[i + 1] == c) {
      lit += c;
      ++i;
      continue;
    }
    if (c == '}') return Status::Error("unmatched '}' in '" + s + "' (write '}}' for a literal brace)");
    if (c != '{') {
      lit += c;
      continue;
    }
    const size_t end = s.find('}', i + 1);
    if (end == std::string::npos) return Status::Error("unmatched '{' in '" + s + "' (write '{{' for a literal brace)");
    if (!lit.empty()) out->push_back({false, lit});
    lit.clear();
    out->push_back({true, s.substr(i + 1, end - i - 1)});
    i = end;
  }
  if (!lit.empty()) out->push_back({false, lit});
  return Status::Ok();
}

Status CheckArg(const StepArg& arg, StepScope scope, const std::vector<std::string>& params) {
  const std::string where = arg.loc.ToString() + ": ";
  std::vector<Token> tokens;
  Status st = Tokenize(arg.text, &tokens);
  if (!st.ok()) return Status::Error(where + st.message());
  std::vector<std::string> all = kSweepNames;
  all.insert(all.end(), kFoldNames.begin(), kFoldNames.end());
  all.insert(all.end(), kCellNames.begin(), kCellNames.end());
  for (const Token& t : tokens) {
    if (!t.placeholder) continue;
    const std::string& n = t.text;
    const bool is_value = n.rfind("value:", 0) == 0;
    if (is_value) {
      const std::string p = n.substr(6);
      if (!Contains(params, p)) {
        std::string msg = where + "{" + n + "}: no grid parameter '" + p + "'";
        const std::string near = NearestWord(p, params);
        if (!near.empty()) msg += " (did you mean '" + near + "'?)";
        return Status::Error(msg);
      }
    } else if (!Contains(all, n)) {
      std::string msg = where + "unknown placeholder {" + n + "}";
      all.push_back("value:NAME");
      const std::string near = NearestWord(n, all);
      if (!near.empty()) return Status::Error(msg + " (did you mean {" + near + "}?)");
      std::string known;
      for (const auto& k : all) known += (known.empty() ? "{" : ", {") + k + "}";
      return Status::Error(msg + " (known: " + known + ")");
    }
    const bool cell_only = is_value || Contains(kCellNames, n);
    if (cell_only && scope != StepScope::kCell) {
      return Status::Error(where + "{" + n + "} depends on the cell; a step shared by " +
                           (scope == StepScope::kFold ? "a fold" : "the sweep") + " cannot use it");
    }
    if (Contains(kFoldNames, n) && scope == StepScope::kSweep) {
      return Status::Error(where + "{" + n + "} depends on the fold; a step shared by the sweep cannot use it");
    }
    if (n == "sets" && tokens.size() != 1) {
      return Status::Error(where + "{sets} must be a whole argument (it expands to several: --set K=V ...)");
    }
  }
  return Status::Ok();
}

std::string ExpandOne(const std::string& s, const Vars& vars) {
  std::vector<Token> tokens;
  ORPOSE_CHECK(Tokenize(s, &tokens).ok());
  std::string out;
  for (const Token& t : tokens) {
    if (!t.placeholder) {
      out += t.text;
      continue;
    }
    auto it = vars.find(t.text);
    ORPOSE_CHECK(it != vars.end());
    out += it->second;
  }
  return out;
}

void Expand(const std::string& s, const Vars& vars, const std::vector<std::string>& sets,
            std::vector<std::string>* out) {
  if (s == "{sets}") {
    out->insert(out->end(), sets.begin(), sets.end());
    return;
  }
  out->push_back(ExpandOne(s, vars));
}

}  // namespace orpose::sweep
