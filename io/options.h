// Options structs described once, read strictly, printed and hashed canonically.
//
// Every stage has an options struct whose fields carry defaults in the header
// (ARCHITECTURE.md "A stage"). One `Describe` method names each field once;
// the generic functions below derive everything else from it, so no "option
// manager" needs to know every stage (STYLE.md, COLMAP "Avoid"):
//
//   struct MedianOptions {
//     int window = 7;        // median window in pixels (odd), §6.2.4.2
//     int threads = 1;       // worker threads; cannot change results
//     void Describe(OptionsDescriber& d) {
//       d.Field("window", &window, "median window in pixels (odd), §6.2.4.2").Range(1, 31);
//       d.Field("threads", &threads, "worker threads").Min(1).NotInKey();
//     }
//     bool Check(std::string* why) const;   // cross-field checks
//   };
//
//   ReadOptions(node, "stages.median", &opts)  -> strict parse, Status with file:line:col
//   OptionsToNode(opts)                        -> the effective values (config show)
//   CanonicalOptions(opts)                     -> exact, order-independent text for cache keys
//
// Canonical form: fields sorted by name, doubles as C99 hex floats ("%a"), so
// 0.1 and 0.10 hash equal and 0.1 and 0.1000000001 do not (STYLE.md, Meshroom
// "Avoid: hashing formatted floats"). Fields marked NotInKey (threads, log
// levels, cache paths) are left out so changing them re-runs nothing.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/config_node.h"
#include "io/status.h"

namespace orpose {

enum class FieldType {
  kBool, kInt, kInt64, kDouble, kString, kIntList, kDoubleList, kStringList, kGroup, kNode
};

struct FieldSpec {
  std::string name;
  FieldType type;
  void* ptr = nullptr;
  std::string doc;
  bool in_key = true;
  bool is_path = false;                      // kString: a file path, resolved against the file that set it
  bool has_min = false, has_max = false;
  double min = 0, max = 0;
  std::vector<std::string> one_of;           // allowed strings (kString, kStringList)
  std::vector<FieldSpec> group;              // kGroup: the sub-struct's fields
  std::function<bool(std::string*)> check;   // kGroup: the sub-struct's Check, if any
};

// Fluent modifiers on a just-declared field.
class FieldDecl {
 public:
  explicit FieldDecl(FieldSpec* spec) : spec_(spec) {}
  FieldDecl& Min(double lo) { spec_->has_min = true; spec_->min = lo; return *this; }
  FieldDecl& Max(double hi) { spec_->has_max = true; spec_->max = hi; return *this; }
  FieldDecl& Range(double lo, double hi) { return Min(lo).Max(hi); }
  FieldDecl& OneOf(std::vector<std::string> values) { spec_->one_of = std::move(values); return *this; }
  // The field cannot change results (threads, logging, paths): left out of cache keys.
  FieldDecl& NotInKey() { spec_->in_key = false; return *this; }
  // A file path: a relative value is resolved against the directory of the
  // config file that set it (a --set value: the working directory), as the
  // pipeline's workspace and recording are.
  FieldDecl& Path() { spec_->is_path = true; return *this; }

 private:
  FieldSpec* spec_;
};

template <class T, class = void>
struct HasCheck : std::false_type {};
template <class T>
struct HasCheck<T, std::void_t<decltype(std::declval<const T&>().Check(nullptr))>> : std::true_type {};

class OptionsDescriber {
 public:
  FieldDecl Field(const char* name, bool* v, const char* doc) { return Add(name, FieldType::kBool, v, doc); }
  FieldDecl Field(const char* name, int* v, const char* doc) { return Add(name, FieldType::kInt, v, doc); }
  FieldDecl Field(const char* name, int64_t* v, const char* doc) { return Add(name, FieldType::kInt64, v, doc); }
  FieldDecl Field(const char* name, double* v, const char* doc) { return Add(name, FieldType::kDouble, v, doc); }
  FieldDecl Field(const char* name, std::string* v, const char* doc) { return Add(name, FieldType::kString, v, doc); }
  FieldDecl Field(const char* name, std::vector<int>* v, const char* doc) { return Add(name, FieldType::kIntList, v, doc); }
  FieldDecl Field(const char* name, std::vector<double>* v, const char* doc) { return Add(name, FieldType::kDoubleList, v, doc); }
  FieldDecl Field(const char* name, std::vector<std::string>* v, const char* doc) { return Add(name, FieldType::kStringList, v, doc); }
  // A free-form subtree read by someone else (e.g. the pipeline's per-stage sections).
  FieldDecl Field(const char* name, ConfigNode* v, const char* doc) { return Add(name, FieldType::kNode, v, doc); }

  // A nested options struct with its own Describe (and optional Check).
  template <class Sub>
  FieldDecl Group(const char* name, Sub* sub, const char* doc) {
    OptionsDescriber inner;
    sub->Describe(inner);
    FieldDecl decl = Add(name, FieldType::kGroup, sub, doc);
    fields_.back().group = std::move(inner.fields_);
    if constexpr (HasCheck<Sub>::value) {
      fields_.back().check = [sub](std::string* why) { return sub->Check(why); };
    }
    return decl;
  }

  std::vector<FieldSpec>& fields() { return fields_; }

 private:
  FieldDecl Add(const char* name, FieldType type, void* ptr, const char* doc);
  std::vector<FieldSpec> fields_;
};

// Describes `opts` (const_cast is safe: the generic readers below only write
// through the pointers in ReadOptions, which takes a non-const object).
template <class T>
std::vector<FieldSpec> DescribeFields(const T& opts) {
  OptionsDescriber d;
  const_cast<T&>(opts).Describe(d);
  return std::move(d.fields());
}

// Type-erased forms, implemented once in options.cc.
Status ReadFields(const ConfigNode& node, const std::string& path, std::vector<FieldSpec>& fields);
// `key_only` leaves out NotInKey fields (what a cache key folder records).
ConfigNode FieldsToNode(const std::vector<FieldSpec>& fields, bool key_only = false);
std::string CanonicalFields(const std::vector<FieldSpec>& fields);
// One line per field: "path.name (type, default X[, range]): doc" — for `orpose stages`.
std::string DocumentFields(const std::vector<FieldSpec>& fields, const std::string& indent = "  ");
std::string FieldTypeName(const FieldSpec& spec);

// Strict read: unknown keys (with the nearest known key suggested), wrong types,
// out-of-range values and a failing Check() are errors naming file:line:column
// and the key path. All problems are reported, one per line. A null or absent
// node leaves the defaults. `path` is the key path of `node` for messages.
template <class T>
Status ReadOptions(const ConfigNode& node, const std::string& path, T* opts) {
  OptionsDescriber d;
  opts->Describe(d);
  ORPOSE_RETURN_IF_ERROR(ReadFields(node, path, d.fields()));
  if constexpr (HasCheck<T>::value) {
    std::string why;
    if (!opts->Check(&why)) {
      return Status::Error(node.location().ToString() + ": " + (path.empty() ? "options" : path) +
                           ": " + why);
    }
  }
  return Status::Ok();
}

template <class T>
ConfigNode OptionsToNode(const T& opts, bool key_only = false) { return FieldsToNode(DescribeFields(opts), key_only); }

template <class T>
std::string CanonicalOptions(const T& opts) { return CanonicalFields(DescribeFields(opts)); }

}  // namespace orpose
