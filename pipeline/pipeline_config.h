// The pipeline config: which recording, which workspace, how to shard, which
// stages with which options. Read strictly like every config (io/options.h);
// a config may `include:` base configs (io/config_node.h).
//
//   include: ../site/defaults.yaml
//   workspace: ../workspace          # relative paths: to the file that sets them
//   recording: ../recordings/or1_day3
//   shards: { frames_per_shard: 50 }
//   select: { frames: [0, 300], views: [0, 2] }
//   executor: { threads: 2, fail_fast: false }
//   stages:
//     depth_decode: { median_window: 7 }
//     features: { type: features, inputs: [depth_decode], descriptors: [ihog, hdd] }
#pragma once

#include <string>
#include <vector>

#include "io/config_node.h"
#include "io/options.h"

namespace orpose {

struct ShardingOptions {
  int frames_per_shard = 50;  // frame groups per shard; shards are aligned to multiples of it
  void Describe(OptionsDescriber& d) {
    d.Field("frames_per_shard", &frames_per_shard,
            "multi-view frame groups per shard (shards align to multiples of it)").Range(1, 1000000);
  }
};

struct SelectionOptions {
  std::vector<int> frames;  // [begin, end) of frame groups; empty = all; end -1 = to the last
  std::vector<int> views;   // camera indices; empty = all
  void Describe(OptionsDescriber& d) {
    d.Field("frames", &frames, "[begin, end) of multi-view frame groups; [] = all, end -1 = to the end");
    d.Field("views", &views, "camera indices to process; [] = all");
  }
  bool Check(std::string* why) const;
};

// Slurm requests (sbatch flags). A stage's `resources:` section overrides
// them for that stage's job array. None can change results.
struct SlurmResources {
  std::string partition;   // --partition; "" = the cluster's default
  std::string time;        // --time, e.g. "02:00:00"; "" = partition default
  std::string mem;         // --mem, e.g. "4G"; "" = partition default
  int cpus_per_task = 1;   // --cpus-per-task (also the shard's thread count)
  std::vector<std::string> sbatch_args;  // further sbatch flags, each one argument
  void Describe(OptionsDescriber& d) {
    d.Field("partition", &partition, "sbatch --partition (\"\" = cluster default)").NotInKey();
    d.Field("time", &time, "sbatch --time limit per task, e.g. 02:00:00").NotInKey();
    d.Field("mem", &mem, "sbatch --mem per task, e.g. 4G").NotInKey();
    d.Field("cpus_per_task", &cpus_per_task, "sbatch --cpus-per-task; the shard's threads").Range(1, 1024).NotInKey();
    d.Field("sbatch_args", &sbatch_args, "further sbatch arguments, one per list item").NotInKey();
  }
};

struct SlurmOptions {
  SlurmResources resources;     // defaults for every stage
  double poll_interval_s = 2;   // squeue polling period
  int max_parallel = 0;         // array throttle (%N); 0 = no limit
  void Describe(OptionsDescriber& d) {
    d.Group("resources", &resources, "default sbatch requests for every stage");
    d.Field("poll_interval_s", &poll_interval_s, "seconds between squeue polls").Range(0.1, 3600).NotInKey();
    d.Field("max_parallel", &max_parallel, "at most this many tasks of one array at once (0 = no limit)")
        .Range(0, 100000).NotInKey();
  }
};

struct ExecutorOptions {
  std::string type = "local";  // local thread pool, or Slurm job arrays
  int threads = 0;             // worker threads; 0 = all cores. Cannot change results.
  bool fail_fast = false;      // stop at the first failed shard
  double progress_interval_s = 10;  // seconds between progress lines when not on a terminal
  void Describe(OptionsDescriber& d) {
    d.Field("type", &type, "executor that runs the shards").OneOf({"local", "slurm"}).NotInKey();
    d.Field("threads", &threads, "worker threads, 0 = all cores (never changes results)").Range(0, 4096).NotInKey();
    d.Field("fail_fast", &fail_fast, "cancel the run at the first failed shard").NotInKey();
    d.Field("progress_interval_s", &progress_interval_s,
            "seconds between progress lines when stderr is not a terminal").Range(0.1, 86400).NotInKey();
    d.Group("slurm", &slurm, "the Slurm executor (executor.type: slurm)");
  }
  SlurmOptions slurm;
};

struct CacheOptions {
  std::string verify = "full";  // how cached outputs are checked before reuse
  void Describe(OptionsDescriber& d) {
    d.Field("verify", &verify,
            "check of cached outputs before reuse: full = content digest, size = file sizes only")
        .OneOf({"full", "size"}).NotInKey();
  }
};

struct PipelineConfig {
  std::string workspace = "workspace";  // cache/ and runs/ live here
  std::string recording;                // recording directory (recording.yaml inside)
  ShardingOptions shards;
  SelectionOptions select;
  ExecutorOptions executor;
  CacheOptions cache;
  ConfigNode stages = ConfigNode::Map();  // instance name -> { type, inputs, options... }

  // Where the config came from (for messages and run records).
  std::string source_file;
  std::vector<std::string> overrides;  // the --set assignments applied, in order
  ConfigNode effective;  // the merged tree as read (before defaults)

  void Describe(OptionsDescriber& d) {
    d.Field("workspace", &workspace, "workspace folder (cache/, runs/); relative to the file that sets it");
    d.Field("recording", &recording, "recording folder; relative to the file that sets it");
    d.Group("shards", &shards, "how work is cut into shards");
    d.Group("select", &select, "which frames and views to process");
    d.Group("executor", &executor, "how shards are run");
    d.Group("cache", &cache, "cache behaviour");
    d.Field("stages", &stages, "stage instances: name -> {type, inputs, options}");
  }
};

// Loads a pipeline config file (with includes) and applies `overrides`
// ("key.path=value" from --set), then reads it strictly. Relative `workspace`
// and `recording` paths are resolved against the directory of the file that
// set them.
Status LoadPipelineConfig(const std::string& path, const std::vector<std::string>& overrides,
                          PipelineConfig* out);

// `value` (a path read from key `key`, dotted: "dataset.root") resolved
// against the directory of the file whose node set it (an included file's
// value against that file); a default (no node) against `top_file`'s
// directory, a --set override (no file) against the working directory.
// Absolute or empty values are returned as is.
std::string ResolveConfigPath(const ConfigNode& root, const std::string& key, const std::string& value,
                              const std::string& top_file);

// Applies one "a.b.c=value" override to a tree; the value is parsed as YAML.
Status ApplyOverride(const std::string& assignment, ConfigNode* root);

}  // namespace orpose
