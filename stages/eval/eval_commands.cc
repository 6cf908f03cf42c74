// The `orpose eval` subcommands: thin — read, call the metric, report.
#include "stages/eval/eval_commands.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "stages/eval/eval_reports.h"
#include "stages/eval/ground_truth.h"
#include "stages/eval/results_io.h"
#include "stages/eval/skeletons3d_io.h"

namespace orpose::eval {
namespace {

using nlohmann::json;

struct Flags {
  std::string gt, dt, protocol, out, plot, prior, interp = "all";
  double alpha = 0.2, iou = 0.5, hit = 0.30, prior_threshold = 0.5;
  bool difficult_from_only_bbox = false;
};

int Usage(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return kExitUsage;
}

void AddCommon(CLI::App* sub, Flags* f, bool three_d) {
  sub->add_option("--gt", f->gt, "ground truth, MVOR-style JSON (camma_mvor_2018.json)")->required();
  auto* dt = sub->add_option("--dt", f->dt,
                             three_d ? "3D skeleton file (JSON or JSON Lines, one object per multi-view frame)"
                                     : "results: COCO result JSON or orpose skeleton file");
  if (!three_d) dt->required();
  sub->add_option("--out", f->out, "write the tables to OUT.md, OUT.csv and OUT.json");
  sub->add_option("--plot", f->plot, "write a plot to this .png or .svg path");
}

// Reads the ground truth and checks the --plot path before any work.
int Open(const Flags& f, EvalGroundTruth* gt) {
  std::string why;
  if (!f.plot.empty() && !IsPlotPath(f.plot, &why)) return Usage("--plot: " + why);
  const Status st = ReadEvalGroundTruth(f.gt, gt);
  return st.ok() ? kExitOk : Usage(st.message());
}

template <typename Plot>
int Report(const Flags& f, const std::vector<Table>& tables, json extra, const Plot* plot) {
  std::printf("%s", FormatText(tables).c_str());
  extra["gt"] = f.gt;
  if (!f.dt.empty()) extra["dt"] = f.dt;
  if (!f.out.empty()) {
    const Status st = WriteTables(f.out, tables, extra);
    if (!st.ok()) return std::fprintf(stderr, "error: %s\n", st.message().c_str()), kExitFailure;
    std::printf("wrote %s.md, %s.csv, %s.json\n", f.out.c_str(), f.out.c_str(), f.out.c_str());
  }
  if (!f.plot.empty() && plot) {
    const Status st = WritePlot(f.plot, *plot);
    if (!st.ok()) return std::fprintf(stderr, "error: %s\n", st.message().c_str()), kExitFailure;
    std::printf("wrote %s\n", f.plot.c_str());
  }
  return kExitOk;
}

int ReadResults(const Flags& f, const EvalGroundTruth& gt, std::vector<Detection2D>* dt, const std::string& path) {
  ResultsNotes notes;
  const Status st = ReadDetections2D(path, gt, dt, &notes);
  if (!st.ok()) return Usage(st.message());
  std::printf("%s: %zu detections (%s)", path.c_str(), dt->size(), notes.format.c_str());
  if (notes.skipped_other_category) std::printf(", %d of other categories skipped", notes.skipped_other_category);
  std::printf("\n\n");
  return kExitOk;
}

int RunPck(const Flags& f) {
  PckOptions o;
  o.alpha = f.alpha;
  std::string why;
  if (!ParsePckProtocol(f.protocol, &o.protocol)) return Usage("--protocol: expected thesis or mvor");
  if (!o.Check(&why)) return Usage(why);
  EvalGroundTruth gt;
  std::vector<Detection2D> dt;
  if (int rc = Open(f, &gt); rc != kExitOk) return rc;
  if (int rc = ReadResults(f, gt, &dt, f.dt); rc != kExitOk) return rc;
  const PckResult r = EvaluatePck(gt.persons, dt, o);
  const BarPlot plot = PckPlot(r, o);
  json extra = {{"command", "eval pck"}, {"protocol", PckProtocolName(o.protocol)}, {"alpha", o.alpha}};
  return Report(f, PckTables(r, o, dt.size()), extra, &plot);
}

int RunAp(const Flags& f) {
  EvalGroundTruth gt;
  std::vector<Detection2D> dt;
  if (f.protocol != "voc" && f.protocol != "coco") return Usage("--protocol: expected voc or coco");
  VocApOptions o;
  o.iou_threshold = f.iou;
  o.interpolation = f.interp == "11" ? VocInterpolation::kElevenPoint : VocInterpolation::kAllPoint;
  std::string why;
  if (!o.Check(&why)) return Usage(why);
  if (int rc = Open(f, &gt); rc != kExitOk) return rc;
  if (int rc = ReadResults(f, gt, &dt, f.dt); rc != kExitOk) return rc;
  if (f.protocol == "coco") {
    const CocoEvalResult r = EvaluateCocoBbox(gt.persons, dt, gt.image_ids);
    const LinePlot plot = CocoPlot(r);
    json stats = json::object();
    for (int k = 0; k < kNumCocoStats; ++k) stats[kCocoStatNames[k]] = r.stats[k];
    json extra = {{"command", "eval ap"}, {"protocol", "coco"}, {"stats", stats}, {"curves", CocoCurvesJson(r)}};
    return Report(f, CocoTables(r), extra, &plot);
  }
  int difficult = 0;
  for (GtPerson2D& p : gt.persons) {
    if (f.difficult_from_only_bbox) p.difficult = !p.has_pose;
    difficult += p.difficult;
  }
  const VocApResult n = EvaluateVocAp(gt.persons, dt, o);
  o.count_difficult = true;
  const VocApResult nd = EvaluateVocAp(gt.persons, dt, o);
  const LinePlot plot = VocPlot(n, nd);
  json extra = {{"command", "eval ap"}, {"protocol", "voc"}, {"iou_threshold", o.iou_threshold},
                {"interpolation", VocInterpolationName(o.interpolation)},
                {"curves", {{"N", CurveJson(n.curve)}, {"N+D", CurveJson(nd.curve)}}}};
  return Report(f, VocTables(n, nd, o, difficult), extra, &plot);
}

int Run3D(const Flags& f) {
  Detection3DOptions o;
  o.hit_distance = f.hit;
  PriorOptions po;
  po.threshold = f.prior_threshold;
  po.alpha = f.alpha;  // the labels' PCK factor (§6.2.3 labels by the thesis's PCK, alpha 0.2)
  std::string why;
  if (f.dt.empty() && f.prior.empty()) return Usage("eval 3d needs --dt (3D skeletons) and/or --prior (2D results)");
  if (!o.Check(&why) || !po.Check(&why)) return Usage(why);
  EvalGroundTruth gt;
  if (int rc = Open(f, &gt); rc != kExitOk) return rc;
  std::vector<Table> tables;
  json extra = {{"command", "eval 3d"}, {"hit_distance_m", o.hit_distance}};
  LinePlot pr;
  BarPlot bars;
  bool have_pr = false;
  if (!f.dt.empty()) {
    std::vector<Detection3D> dt;
    const Status st = ReadDetections3D(f.dt, gt, &dt);
    if (!st.ok()) return Usage(st.message());
    std::printf("%s: %zu 3D skeletons\n\n", f.dt.c_str(), dt.size());
    const Detection3DResult det = EvaluateDetection3D(gt.persons3d, dt, o);
    const JointErrors3D err = EvaluateJointErrors3D(gt.persons3d, dt, det);
    tables = Eval3DTables(det, err, o);
    extra["curves"] = {{"3D", CurveJson(det.curve)}};
    pr = Detection3DPlot(det);
    have_pr = true;
  }
  if (!f.prior.empty()) {
    std::vector<Detection2D> dt;
    if (int rc = ReadResults(f, gt, &dt, f.prior); rc != kExitOk) return rc;
    for (const Detection2D& d : dt) {
      if (d.prior.empty() || d.prior.size() != dt[0].prior.size()) {
        return Usage("'" + f.prior + "': detection " + std::to_string(d.index) + " (image " +
                     std::to_string(d.image_id) + "): every result needs 'prior' with " +
                     std::to_string(std::max<size_t>(1, dt[0].prior.size())) + " value(s)");
      }
    }
    const PriorAccuracyResult r = EvaluatePriorAccuracy(gt.persons, dt, po);
    for (Table& t : PriorTables(r, po)) tables.push_back(t);
    extra["prior"] = f.prior;
    extra["prior_threshold"] = po.threshold;
    extra["prior_alpha"] = po.alpha;
    bars = PriorPlot(r);
  }
  return have_pr ? Report(f, tables, extra, &pr) : Report(f, tables, extra, &bars);
}

std::function<int()> SetupEval(CLI::App* sub, const CliEnv&) {
  sub->require_subcommand(1);
  auto mode = std::make_shared<std::string>();
  // One set of flags per subcommand, each at its defaults.
  auto fp = std::make_shared<Flags>(), fa = std::make_shared<Flags>(), f3 = std::make_shared<Flags>();
  fp->protocol = "mvor";
  fa->protocol = "voc";
  CLI::App* pck = sub->add_subcommand("pck", "PCK of 2D poses (thesis §5.3.3 or MVOR's protocol)");
  AddCommon(pck, fp.get(), false);
  pck->add_option("--protocol", fp->protocol, "thesis or mvor")->capture_default_str();
  pck->add_option("--alpha", fp->alpha, "threshold as a fraction of the person's scale")->capture_default_str();
  pck->callback([mode] { *mode = "pck"; });
  CLI::App* ap = sub->add_subcommand("ap", "person detection AP: VOC-style N and N+D (Table 5.3) or COCO bbox");
  AddCommon(ap, fa.get(), false);
  ap->add_option("--protocol", fa->protocol, "voc or coco")->capture_default_str();
  ap->add_option("--iou", fa->iou, "VOC: a match needs IoU above this")->capture_default_str();
  ap->add_option("--interp", fa->interp, "VOC: all (VOC2010+ all-point) or 11 (VOC2007 11-point)")
      ->check(CLI::IsMember({"all", "11"}))
      ->capture_default_str();
  ap->add_flag("--difficult-from-only-bbox", fa->difficult_from_only_bbox,
               "VOC: treat box-only annotations as difficult (MVOR has no difficult flag; a proxy)");
  ap->callback([mode] { *mode = "ap"; });
  CLI::App* d3 = sub->add_subcommand("3d", "3D detection PR and joint error by views (§6.3.3), RF-prior accuracy");
  AddCommon(d3, f3.get(), true);
  d3->add_option("--prior", f3->prior, "2D results carrying 'prior' per skeleton: RF-prior accuracy (§6.3.2)");
  d3->add_option("--hit-distance", f3->hit, "metres; head and neck must both be closer")->capture_default_str();
  d3->add_option("--prior-threshold", f3->prior_threshold, "P(valid) at or above which the prior keeps a skeleton")
      ->capture_default_str();
  d3->add_option("--alpha", f3->alpha,
                 "--prior: PCK factor of the valid/spurious labels (head, neck, shoulders within alpha * max(w, h); "
                 "the thesis: 0.2)")
      ->capture_default_str();
  d3->callback([mode] { *mode = "3d"; });
  return [fp, fa, f3, mode] {
    if (*mode == "pck") return RunPck(*fp);
    if (*mode == "ap") return RunAp(*fa);
    return Run3D(*f3);
  };
}

}  // namespace

void AddEvalCommands(CommandTable* table) {
  table->Add({"eval", "evaluate results against ground truth: PCK, AP (VOC, COCO), 3D", SetupEval});
}

}  // namespace orpose::eval
