#include "stages/sweep/sweep_runner.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "io/atomic_file.h"
#include "pipeline/interrupt.h"
#include "pipeline/progress.h"
#include "pipeline/subprocess.h"
#include "stages/sweep/step_process.h"
#include "stages/sweep/sweep_metrics.h"

namespace orpose::sweep {
namespace {

bool Succeeded(UnitOutcome o) {
  return o == UnitOutcome::kCached || o == UnitOutcome::kReread || o == UnitOutcome::kRan;
}

// Reads every metric of a cell unit; the first that fails is the error.
Status ReadMetrics(const SweepConfig& cfg, const Unit& unit, std::map<std::string, double>* out) {
  out->clear();
  for (size_t k = 0; k < cfg.metrics.size(); ++k) {
    double v = 0;
    ORPOSE_RETURN_IF_ERROR(ReadMetric(cfg.metrics[k], unit.metric_files[k], &v));
    (*out)[cfg.metrics[k].name] = v;
  }
  return Status::Ok();
}

// One shell word: as is when nothing in it is special to a shell.
std::string Word(const std::string& a) {
  bool plain = !a.empty();
  for (unsigned char c : a)
    plain = plain && (std::isalnum(c) || std::string("_-./=,:+@%").find(static_cast<char>(c)) != std::string::npos);
  return plain ? a : ShellQuote(a);
}

std::string QuoteCommand(const std::string& program, const std::vector<std::string>& argv) {
  std::string s = Word(program);
  for (const auto& a : argv) s += " " + Word(a);
  return s;
}

class Runner {
 public:
  Runner(const SweepConfig& cfg, const SweepPlan& plan, const SweepRunOptions& opt, const std::vector<bool>& needed,
         SweepReport* report)
      : cfg_(cfg), plan_(plan), opt_(opt), needed_(needed), report_(report) {
    program_ = opt.program.empty() ? SelfExecutable() : opt.program;
    const size_t n = plan.units.size();
    dependents_.resize(n);
    pending_.assign(n, 0);
    // The first needed cell of each fold runs before that fold's other cells
    // (an ordering, not a dependency: they run whatever its outcome), so the
    // intermediates every cell shares through the pipeline cache are computed
    // by one process rather than raced by several.
    std::vector<int> first_cell(plan.folds.size(), -1);
    for (size_t u = 0; u < n; ++u) {
      if (!needed_[u]) continue;
      ++total_;
      const Unit& unit = plan.units[u];
      for (int d : unit.deps) {
        dependents_[d].push_back({static_cast<int>(u), true});
        ++pending_[u];
      }
      if (unit.kind == UnitKind::kCell) {
        int& first = first_cell[unit.fold];
        if (first < 0) {
          first = static_cast<int>(u);
        } else {
          dependents_[first].push_back({static_cast<int>(u), false});
          ++pending_[u];
        }
      }
      if (pending_[u] == 0) ready_.insert(static_cast<int>(u));
    }
  }

  void Run() {
    if (opt_.progress) progress_ = std::make_unique<ProgressReporter>("units", total_, opt_.progress_interval_s);
    const int parallel = opt_.parallel > 0 ? opt_.parallel : cfg_.parallel;
    const int threads = std::max(1, std::min(parallel, total_));
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back([this] { Work(); });
    for (auto& t : pool) t.join();
    if (progress_) progress_->Finish();
  }

 private:
  void Work() {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait(lock, [this] { return !ready_.empty() || finished_ == total_; });
      if (finished_ == total_) return;
      const int u = *ready_.begin();
      ready_.erase(ready_.begin());
      lock.unlock();
      UnitResult r;
      std::optional<DoneRecord> done;
      if (Interrupted()) {
        r.outcome = UnitOutcome::kInterrupted;
        r.message = "not started (interrupted)";
      } else {
        r = Process(plan_.units[u], &done);
      }
      lock.lock();
      Finish(u, r, done);
      cv_.notify_all();
    }
  }

  // Records a unit's end (under mu_); releases or blocks its dependents.
  void Finish(int u, const UnitResult& r, const std::optional<DoneRecord>& done) {
    report_->units[u] = r;
    report_->done[u] = done;
    Announce(u);
    for (const auto& [d, hard] : dependents_[u]) {
      if (!needed_[d]) continue;
      if (Succeeded(r.outcome) || (!hard && r.outcome != UnitOutcome::kInterrupted)) {
        if (--pending_[d] == 0 && report_->units[d].outcome == UnitOutcome::kSkipped) ready_.insert(d);
      } else if (report_->units[d].outcome == UnitOutcome::kSkipped) {
        UnitResult b;
        b.outcome = r.outcome == UnitOutcome::kInterrupted ? UnitOutcome::kInterrupted : UnitOutcome::kBlocked;
        b.message = "needs " + plan_.units[u].id + ", which " +
                    (r.outcome == UnitOutcome::kInterrupted ? "was interrupted" : "failed");
        Finish(d, b, std::nullopt);
      }
    }
  }

  void Announce(int u) {
    ++finished_;
    const UnitResult& r = report_->units[u];
    const Unit& unit = plan_.units[u];
    char head[64];
    const int digits = static_cast<int>(std::to_string(total_).size());
    std::snprintf(head, sizeof head, "[%*d/%d] %-11s ", digits, finished_, total_,
                  r.outcome == UnitOutcome::kFailed ? "FAILED" : UnitOutcomeName(r.outcome));
    std::string line = head + unit.id;
    if (r.outcome == UnitOutcome::kRan) {
      char t[32];
      std::snprintf(t, sizeof t, "  %.1f s", r.wall_s);
      line += t;
    }
    if (!r.message.empty()) line += ": " + r.message;
    if (progress_ && ProgressReporter::StderrIsTerminal()) std::fprintf(stderr, "\r\033[K");
    std::fprintf(opt_.out, "%s\n", line.c_str());
    std::fflush(opt_.out);
    if (progress_) progress_->Advance(1);
  }

  UnitResult Process(const Unit& unit, std::optional<DoneRecord>* done) {
    UnitResult r;
    DoneRecord rec;
    const UnitState state = InspectUnit(unit, &rec);
    if (!opt_.force && state == UnitState::kDone) {
      r.outcome = UnitOutcome::kCached;
      *done = rec;
      return r;
    }
    if (!opt_.force && state == UnitState::kMetricsStale && ReadMetrics(cfg_, unit, &rec.metrics).ok()) {
      rec.metrics_digest = unit.metrics_digest;
      if (WriteDone(unit, rec).ok()) {
        r.outcome = UnitOutcome::kReread;
        *done = rec;
        return r;
      }
    }
    ClearState(unit.dir);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string logs = unit.dir + "/logs";
    Status st = MakeDirs(logs);
    FailedRecord fail;
    for (size_t i = 0; st.ok() && i < unit.commands.size(); ++i) {
      const int s = unit.steps[i];
      const std::string stem = logs + "/step" + std::to_string(s + 1);
      std::vector<std::string> argv{program_};
      argv.insert(argv.end(), unit.commands[i].begin(), unit.commands[i].end());
      StepResult sr;
      st = RunStep(argv, cfg_.config_dir, stem + ".out", stem + ".err", &sr);
      if (st.ok() && sr.exit_code == 0) continue;
      fail.step = s;
      fail.command = argv;
      fail.exit_code = sr.exit_code;
      fail.signal = sr.signal;
      fail.log = stem + ".err";
      fail.stderr_tail = FileTail(fail.log);
      const std::string what = cfg_.steps[s].Describe(s);
      fail.message = !st.ok() ? what + ": " + st.message()
                     : sr.signal ? what + " was killed by signal " + std::to_string(sr.signal)
                                 : what + " exited with code " + std::to_string(sr.exit_code);
      if (st.ok()) st = Status::Error(fail.message);
    }
    if (st.ok() && unit.kind == UnitKind::kCell) {
      st = ReadMetrics(cfg_, unit, &rec.metrics);
      if (!st.ok()) fail.message = st.message();
    } else if (!st.ok() && fail.message.empty()) {
      fail.message = st.message();
    }
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!st.ok()) {
      if (Interrupted()) {  // the child saw the same Ctrl-C: not a failure of the unit
        r.outcome = UnitOutcome::kInterrupted;
        r.message = "interrupted; runs again next time";
        return r;
      }
      r.outcome = UnitOutcome::kFailed;
      r.message = fail.message;
      Status w = WriteFailed(unit, fail);
      if (!w.ok()) r.message += " (and failed.json could not be written: " + w.message() + ")";
      else r.message += " [" + unit.dir + "/failed.json]";
      return r;
    }
    rec.digest = unit.digest;
    rec.metrics_digest = unit.metrics_digest;
    rec.wall_s = r.wall_s;
    rec.finished.clear();
    rec.orpose.clear();  // this version
    st = WriteDone(unit, rec);
    if (!st.ok()) {
      r.outcome = UnitOutcome::kFailed;
      r.message = st.message();
      return r;
    }
    ReadDone(unit.dir, &rec);
    *done = rec;
    r.outcome = UnitOutcome::kRan;
    return r;
  }

  const SweepConfig& cfg_;
  const SweepPlan& plan_;
  const SweepRunOptions& opt_;
  const std::vector<bool>& needed_;
  SweepReport* report_;
  std::string program_;
  std::vector<std::vector<std::pair<int, bool>>> dependents_;  // (unit, hard: needs it done)
  std::vector<int> pending_;
  std::set<int> ready_;  // lowest index first: plan order
  int total_ = 0, finished_ = 0;
  std::mutex mu_;
  std::condition_variable cv_;
  std::unique_ptr<ProgressReporter> progress_;
};

}  // namespace

const char* UnitOutcomeName(UnitOutcome o) {
  switch (o) {
    case UnitOutcome::kSkipped: return "skipped";
    case UnitOutcome::kCached: return "cached";
    case UnitOutcome::kReread: return "re-read";
    case UnitOutcome::kRan: return "ran";
    case UnitOutcome::kFailed: return "failed";
    case UnitOutcome::kBlocked: return "blocked";
    case UnitOutcome::kInterrupted: return "interrupted";
  }
  return "?";
}

int SweepReport::Count(UnitOutcome o) const {
  int n = 0;
  for (const auto& u : units) n += u.outcome == o;
  return n;
}

bool SweepReport::ok() const {
  return Count(UnitOutcome::kFailed) + Count(UnitOutcome::kBlocked) + Count(UnitOutcome::kInterrupted) == 0;
}

Status SelectCells(const SweepPlan& plan, const std::vector<std::string>& only, std::vector<bool>* selected) {
  selected->assign(plan.cells.size(), only.empty());
  std::vector<std::string> names;
  for (const Cell& c : plan.cells) names.push_back(c.slug);
  for (const std::string& want : only) {
    bool hit = false;
    for (size_t c = 0; c < plan.cells.size(); ++c) {
      const Cell& cell = plan.cells[c];
      bool match = cell.slug == want || cell.label == want;
      for (const std::string& v : cell.value_labels) match = match || v == want || Slugify(v) == want;
      if (match) (*selected)[c] = hit = true;
    }
    if (hit) continue;
    std::string msg = "--only '" + want + "': no such cell";
    const std::string near = NearestWord(want, names);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    std::string all;
    for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
    return Status::Error(msg + "; cells: " + all);
  }
  return Status::Ok();
}

std::vector<bool> NeededUnits(const SweepPlan& plan, const std::vector<bool>& selected) {
  std::vector<bool> needed(plan.units.size(), false);
  std::vector<int> stack;
  for (size_t u = 0; u < plan.units.size(); ++u) {
    const Unit& unit = plan.units[u];
    if (unit.kind == UnitKind::kCell && selected[unit.cell]) stack.push_back(static_cast<int>(u));
  }
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    if (needed[u]) continue;
    needed[u] = true;
    for (int d : plan.units[u].deps) stack.push_back(d);
  }
  return needed;
}

std::vector<std::optional<DoneRecord>> CollectDone(const SweepPlan& plan) {
  std::vector<std::optional<DoneRecord>> out(plan.units.size());
  for (size_t u = 0; u < plan.units.size(); ++u) {
    DoneRecord rec;
    if (InspectUnit(plan.units[u], &rec) == UnitState::kDone) out[u] = rec;
  }
  return out;
}

std::string DescribePlan(const SweepConfig& cfg, const SweepPlan& plan, const std::vector<bool>& needed,
                         const std::string& program) {
  std::string s = "# sweep '" + cfg.name + "': " + std::to_string(plan.cells.size()) + " cells x " +
                  std::to_string(plan.folds.size()) + " folds; steps run in " + cfg.config_dir + "\n";
  std::map<UnitState, int> counts;
  int n = 0;
  for (size_t u = 0; u < plan.units.size(); ++u) {
    if (!needed[u]) continue;
    const Unit& unit = plan.units[u];
    const UnitState st = InspectUnit(unit);
    ++counts[st];
    ++n;
    std::string what = unit.kind == UnitKind::kCell ? "cell " + plan.cells[unit.cell].label + ", fold " +
                                                          plan.folds[unit.fold].name
                       : unit.kind == UnitKind::kFold ? "shared by fold " + plan.folds[unit.fold].name
                                                      : "shared by the sweep";
    s += "\n" + unit.id + " [" + UnitStateName(st) + "] (" + what + ")\n  dir: " + unit.dir + "\n";
    for (size_t i = 0; i < unit.commands.size(); ++i) s += "  $ " + QuoteCommand(program, unit.commands[i]) + "\n";
    for (size_t k = 0; k < unit.metric_files.size(); ++k)
      s += "  metric " + cfg.metrics[k].name + " <- " + unit.metric_files[k] + " : " + cfg.metrics[k].path + "\n";
  }
  s += "\n" + std::to_string(n) + " units: " + std::to_string(counts[UnitState::kDone]) + " done, " +
       std::to_string(n - counts[UnitState::kDone]) + " to run (" + std::to_string(counts[UnitState::kMissing]) +
       " missing, " + std::to_string(counts[UnitState::kStale]) + " stale, " +
       std::to_string(counts[UnitState::kMetricsStale]) + " metrics stale, " +
       std::to_string(counts[UnitState::kFailed]) + " failed before)\n";
  return s;
}

Status RunSweep(const SweepConfig& cfg, const SweepPlan& plan, const SweepRunOptions& options, SweepReport* report) {
  std::vector<bool> selected;
  ORPOSE_RETURN_IF_ERROR(SelectCells(plan, options.only, &selected));
  const std::vector<bool> needed = NeededUnits(plan, selected);
  ORPOSE_RETURN_IF_ERROR(MakeDirs(cfg.workdir));
  const std::string lock_path = cfg.workdir + "/.sweep.lock";
  const int fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error("cannot open '" + lock_path + "'");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return Status::Error("another `orpose sweep` is running in '" + cfg.workdir + "' (" + lock_path + " is locked)");
  }
  Status st = WriteFileAtomic(cfg.workdir + "/sweep.yaml",
                              "# the effective sweep config of the last run (" + cfg.config_file + ", --set applied)\n" +
                                  ToYaml(cfg.effective));
  if (st.ok()) {
    report->units.assign(plan.units.size(), UnitResult{});
    report->done.assign(plan.units.size(), std::nullopt);
    Runner runner(cfg, plan, options, needed, report);
    runner.Run();
    // Cells not selected still feed the summary with what they hold.
    const auto on_disk = CollectDone(plan);
    for (size_t u = 0; u < plan.units.size(); ++u)
      if (!needed[u]) report->done[u] = on_disk[u];
  }
  ::close(fd);
  return st;
}

}  // namespace orpose::sweep
