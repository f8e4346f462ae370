#include "study/case_report/case_figures.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "model/kinematics.h"
#include "report/plot.h"
#include "study/config/surface_config.h"
#include "study/run/reference.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;

// At most ~4000 points per curve: enough for a 900 px figure.
size_t Stride(const RunOutcome& out) {
  return std::max<size_t>(1, out.log.ticks.size() / 4000);
}

report::Series TimeSeries(
    const std::string& label, const RunOutcome& out,
    const std::function<double(const TickRecord&)>& value) {
  report::Series s;
  s.label = label;
  for (size_t k = 0; k < out.log.ticks.size(); k += Stride(out)) {
    s.x.push_back(out.log.ticks[k].t_s);
    s.y.push_back(value(out.log.ticks[k]));
  }
  return s;
}

report::Series Constant(const std::string& label, double t0, double t1,
                        double y) {
  return {label, {t0, t1}, {y, y}};
}

// A case's figures: written one by one, drawn by one gnuplot at the end.
struct FigureBatch {
  fs::path dir;
  std::vector<std::string> stems;
};

std::string Write(const report::LinePlot& plot, FigureBatch* batch,
                  const std::string& stem) {
  report::WritePlotFiles(plot, batch->dir.string(), stem);
  batch->stems.push_back(stem);
  return "figures/" + stem + ".png";
}

// The runs of a case share one figure per quantity against time.
struct CaseRuns {
  const std::string& name;
  const std::vector<const RunConfig*>& cfgs;
  const std::vector<const RunOutcome*>& outs;

  std::vector<report::Series> Each(
      const std::function<double(const TickRecord&)>& value) const {
    std::vector<report::Series> series;
    for (size_t i = 0; i < cfgs.size(); ++i)
      if (!outs[i]->log.ticks.empty())
        series.push_back(TimeSeries(cfgs[i]->run_name, *outs[i], value));
    return series;
  }
  // The first run with a log (a failed run may have none), or null.
  const RunOutcome* FirstLogged() const {
    for (const RunOutcome* o : outs)
      if (!o->log.ticks.empty()) return o;
    return nullptr;
  }
};

std::string WriteTauNormFigure(const CaseRuns& c, FigureBatch* batch) {
  report::LinePlot p;
  p.title = c.name + ": norm of the contact joint torque";
  p.x_label = "t [s]";
  p.y_label = "||{/Symbol t}|| = ||J^T F|| [N m]";
  p.series = c.Each([](const TickRecord& r) { return r.tau_norm_Nm; });
  return Write(p, batch, c.name + "_tau_norm");
}

std::string WriteForceFigure(const CaseRuns& c, FigureBatch* batch) {
  report::LinePlot p;
  p.title = c.name + ": normal contact force";
  p.x_label = "t [s]";
  p.y_label = "normal force [N]";
  p.series = c.Each([](const TickRecord& r) { return r.force_N; });
  p.series.push_back(
      TimeSeries("F_d", *c.FirstLogged(),
                 [](const TickRecord& r) { return r.force_desired_N; }));
  return Write(p, batch, c.name + "_force");
}

std::string WritePositionErrorFigure(const CaseRuns& c, FigureBatch* batch) {
  report::LinePlot p;
  p.title = c.name + ": position error along the surface";
  p.x_label = "t [s]";
  p.y_label = "position error [m]";
  p.log_y = true;
  p.series = c.Each(
      [](const TickRecord& r) { return std::max(r.position_error_m, 1e-12); });
  return Write(p, batch, c.name + "_position_error");
}

// Runs whose k̂_f is estimated online: k̂_f of every run, that of the first
// ok run's offline fit per segment, and the material's tangent stiffness
// along that run's path (dashed; held through losses of contact; where the
// material depends on the path, another run's may differ).
std::string WriteKfEstimateFigure(const CaseRuns& c, FigureBatch* batch) {
  report::LinePlot p;
  p.title = c.name + ": the controller's k_f estimate";
  p.x_label = "t [s]";
  p.y_label = "k_f [N/m]";
  p.log_y = true;
  p.series = c.Each([](const TickRecord& r) { return r.k_f_hat_N_per_m; });
  size_t ref = 0;
  while (ref < c.outs.size() && (c.outs[ref]->log.ticks.empty() ||
                                 c.outs[ref]->status != RunStatus::kOk))
    ++ref;
  const bool any_ok = ref < c.outs.size();
  const std::string label =
      "true k_f (" + (any_ok ? c.cfgs[ref]->run_name : "first run") + ")";
  double held = 0;
  report::Series truth =
      TimeSeries(label, any_ok ? *c.outs[ref] : *c.FirstLogged(),
                 [&held](const TickRecord& r) {
                   if (r.k_f_true_N_per_m > 0) held = r.k_f_true_N_per_m;
                   return held > 0 ? held : r.k_f_hat_N_per_m;
                 });
  // That run's offline fit, segment by segment (metrics.k_f_estimate).
  if (any_ok) {
    report::Series fit;
    fit.label = "offline fit (" + c.cfgs[ref]->run_name + ")";
    for (const StiffnessSegment& seg :
         c.outs[ref]->metrics.k_f_estimate.segments) {
      const auto& values = seg.offline_fit.values;
      const std::optional<double> k =
          values ? values->k_f_N_per_m : std::nullopt;
      if (!k || !(*k > 0)) continue;
      fit.x.insert(fit.x.end(), {seg.change_end_s, seg.end_s});
      fit.y.insert(fit.y.end(), 2, *k);
    }
    if (!fit.x.empty()) p.series.push_back(std::move(fit));
  }
  p.series.push_back(std::move(truth));
  p.dashed_tail = 1;
  return Write(p, batch, c.name + "_k_f_estimate");
}

// The normal force error of every run against the recovery band (dashed).
std::string WriteNormalForceErrorFigure(const CaseRuns& c, FigureBatch* batch) {
  report::LinePlot p;
  p.title = c.name + ": normal force error";
  p.x_label = "t [s]";
  p.y_label = "|F_n - F_{d,n}| [N]";
  p.log_y = true;
  p.series = c.Each([](const TickRecord& r) {
    return std::max(r.normal_force_error_N, 1e-6);
  });
  const RunOutcome& first = *c.FirstLogged();
  p.series.push_back(Constant("recovery band", first.log.ticks.front().t_s,
                              first.log.ticks.back().t_s,
                              c.cfgs.front()->report.recovery_band_N));
  p.dashed_tail = 1;
  return Write(p, batch, c.name + "_normal_force_error");
}

// The lowest lower and the highest upper bound as dashed lines over [t0, t1]:
// only finite ones (a continuous joint has no position limit).
void AddLimitLines(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                   double t0, double t1, report::LinePlot* p) {
  p->dashed_tail = 0;
  if (std::isfinite(lo.minCoeff())) {
    p->series.push_back(Constant("lower limit", t0, t1, lo.minCoeff()));
    ++p->dashed_tail;
  }
  if (std::isfinite(hi.maxCoeff())) {
    p->series.push_back(Constant("upper limit", t0, t1, hi.maxCoeff()));
    ++p->dashed_tail;
  }
}

// The tool axis's angle from z_d, every run (cases with the orientation task).
std::string WriteOrientationErrorFigure(const CaseRuns& c, FigureBatch* batch) {
  report::LinePlot p;
  p.title = c.name + ": orientation error of the tool axis";
  p.x_label = "t [s]";
  p.y_label = "orientation error [rad]";
  p.series =
      c.Each([](const TickRecord& r) { return r.orientation_error_rad; });
  return Write(p, batch, c.name + "_orientation_error");
}

// The paper's comparison of the two controllers: each joint of the RNN run
// (solid) and of the JMPI run (dashed) in one figure, with the limits.
std::string WriteRnnVsJmpiFigure(const CaseRuns& c, size_t rnn, size_t jmpi,
                                 FigureBatch* batch) {
  const RunOutcome& a = *c.outs[rnn];
  const RunOutcome& b = *c.outs[jmpi];
  const int n = a.log.num_dofs;
  report::LinePlot p;
  p.title = c.name + ": joint angles, " + c.cfgs[rnn]->run_name + " and " +
            c.cfgs[jmpi]->run_name;
  p.x_label = "t [s]";
  p.y_label = "{/Symbol q} [rad]";
  for (const auto& [run, out] : {std::pair{rnn, &a}, std::pair{jmpi, &b}})
    for (int j = 0; j < n; ++j)
      p.series.push_back(
          TimeSeries(c.cfgs[run]->run_name + " joint " + std::to_string(j + 1),
                     *out, [=](const TickRecord& r) { return r.q[j]; }));
  // Same colour for a joint in both runs, solid for the first, dashed after.
  p.paired_styles = n;
  const RunConfig& cfg = *c.cfgs[rnn];
  AddLimitLines(cfg.bounds.q_min, cfg.bounds.q_max, a.log.ticks.front().t_s,
                a.log.ticks.back().t_s, &p);
  return Write(p, batch, c.name + "_rnn_vs_jmpi_joints");
}

// Spatial arms: the tool's path from above against the desired one, x_d(t)
// of the reference at the logged instants.
std::string WriteTrajectoryFigure(const std::string& name, const RunConfig& cfg,
                                  const RunOutcome& out, FigureBatch* batch) {
  const std::shared_ptr<const surfaces::Surface> surface =
      MakeSurface(cfg.surface);
  report::LinePlot p;
  p.title = name + " / " + cfg.run_name + ": tool path from above";
  p.x_label = "x [m]";
  p.y_label = "y [m]";
  p.equal_axes = true;
  report::Series actual{"tool", {}, {}}, desired{"desired", {}, {}};
  for (size_t k = 0; k < out.log.ticks.size(); k += Stride(out)) {
    const TickRecord& r = out.log.ticks[k];
    actual.x.push_back(r.p_W.x());
    actual.y.push_back(r.p_W.y());
    const control::TaskReference ref = CalcReference(
        cfg.reference, cfg.orientation, cfg.robot_model(), *surface, r.t_s);
    desired.x.push_back(ref.x_d[0]);
    desired.y.push_back(ref.x_d[1]);
  }
  p.series = {std::move(desired), std::move(actual)};
  return Write(p, batch, name + "_" + cfg.run_name + "_trajectory");
}

// Joint angles or speeds of one run, with the extreme limits as dashed lines.
std::string WriteJointFigure(const std::string& name, const RunConfig& cfg,
                             const RunOutcome& out, bool speeds,
                             FigureBatch* batch) {
  const int n = out.log.num_dofs;
  const double t0 = out.log.ticks.front().t_s, t1 = out.log.ticks.back().t_s;
  report::LinePlot p;
  p.title = name + " / " + cfg.run_name +
            (speeds ? ": joint speeds" : ": joint angles");
  p.x_label = "t [s]";
  p.y_label = speeds ? "d{/Symbol q}/dt [rad/s]" : "{/Symbol q} [rad]";
  for (int j = 0; j < n; ++j) {
    p.series.push_back(TimeSeries(
        "joint " + std::to_string(j + 1), out,
        [=](const TickRecord& r) { return speeds ? r.dq[j] : r.q[j]; }));
  }
  const Eigen::VectorXd& lo = speeds ? cfg.bounds.dq_min : cfg.bounds.q_min;
  const Eigen::VectorXd& hi = speeds ? cfg.bounds.dq_max : cfg.bounds.q_max;
  AddLimitLines(lo, hi, t0, t1, &p);
  return Write(
      p, batch,
      name + "_" + cfg.run_name + (speeds ? "_joint_speeds" : "_joints"));
}

// Fig. 4(a) style, planar arms: the tool path, the arm at six instants and
// the surface's trace.
std::string WritePathFigure(const std::string& name, const RunConfig& cfg,
                            const RunOutcome& out, FigureBatch* batch) {
  const model::RobotModel& robot = cfg.robot_model();
  report::LinePlot p;
  p.title = name + " / " + cfg.run_name + ": tool path and arm poses";
  p.x_label = "x [m]";
  p.y_label = "y [m]";
  p.equal_axes = true;
  p.series.push_back(TimeSeries("tool path", out,
                                [](const TickRecord& r) { return r.p_W.y(); }));
  p.series.back().x.clear();
  for (size_t k = 0; k < out.log.ticks.size(); k += Stride(out))
    p.series.back().x.push_back(out.log.ticks[k].p_W.x());
  for (int s = 0; s < 6; ++s) {
    const TickRecord& r = out.log.ticks[(out.log.ticks.size() - 1) * s / 5];
    const model::ChainPose pose = model::CalcChainPose(robot, r.q);
    report::Series arm;
    char label[32];
    std::snprintf(label, sizeof label, "arm at %.1f s", r.t_s);
    arm.label = label;
    for (const Eigen::Vector3d& pj : pose.p_WJ) {
      arm.x.push_back(pj.x());
      arm.y.push_back(pj.y());
    }
    arm.x.push_back(pose.X_WT.translation().x());
    arm.y.push_back(pose.X_WT.translation().y());
    p.series.push_back(std::move(arm));
  }
  // The view: the arm and the path with a margin; the surface's trace runs
  // across the whole reach and is cut at the view's edge.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const report::Series& series : p.series) {
    for (size_t i = 0; i < series.x.size(); ++i) {
      x0 = std::min(x0, series.x[i]);
      x1 = std::max(x1, series.x[i]);
      y0 = std::min(y0, series.y[i]);
      y1 = std::max(y1, series.y[i]);
    }
  }
  const double margin = 0.15 * std::max(x1 - x0, y1 - y0) + 1e-3;
  p.axes_range = {x0 - margin, x1 + margin, y0 - margin, y1 + margin};
  report::Series surface{"surface", {}, {}};
  for (const Eigen::Vector3d& v : MakeSurface(cfg.surface)->MakePlanarTrace()) {
    surface.x.push_back(v.x());
    surface.y.push_back(v.y());
  }
  p.series.push_back(std::move(surface));
  return Write(p, batch, name + "_" + cfg.run_name + "_path");
}

// The figures every run of the case shares.
std::vector<std::string> WriteOverlayFigures(const CaseRuns& runs,
                                             FigureBatch* batch) {
  const auto& cfgs = runs.cfgs;
  const auto& outs = runs.outs;
  std::vector<std::string> paths = {WriteTauNormFigure(runs, batch),
                                    WriteForceFigure(runs, batch),
                                    WritePositionErrorFigure(runs, batch)};
  const bool orientation =
      std::any_of(cfgs.begin(), cfgs.end(),
                  [](const RunConfig* c) { return c->orientation.enabled; });
  if (orientation) paths.push_back(WriteOrientationErrorFigure(runs, batch));
  const bool estimated =
      std::any_of(cfgs.begin(), cfgs.end(), [](const RunConfig* c) {
        return c->controller.k_f_estimator.has_value();
      });
  if (estimated) {
    paths.push_back(WriteKfEstimateFigure(runs, batch));
    paths.push_back(WriteNormalForceErrorFigure(runs, batch));
  }
  // The first RNN run and the first JMPI run, both logged, side by side.
  std::optional<size_t> rnn, jmpi;
  for (size_t i = 0; i < cfgs.size(); ++i) {
    if (outs[i]->log.ticks.empty()) continue;
    switch (cfgs[i]->controller.variant) {
      case Variant::kJmpi:
        if (!jmpi) jmpi = i;
        break;
      case Variant::kRnn:
      case Variant::kRnnNoOpt:
        if (!rnn && cfgs[i]->controller.formulation.optimise) rnn = i;
        break;
    }
  }
  if (rnn && jmpi)
    paths.push_back(WriteRnnVsJmpiFigure(runs, *rnn, *jmpi, batch));
  return paths;
}

}  // namespace

std::vector<std::string> WriteCaseFigures(
    const std::string& name, const std::vector<const RunConfig*>& cfgs,
    const std::vector<const RunOutcome*>& outs, const fs::path& dir,
    bool overlays) {
  const CaseRuns runs{name, cfgs, outs};
  if (!runs.FirstLogged()) return {};  // no run of the case has a log
  FigureBatch batch{dir, {}};
  std::vector<std::string> paths;
  if (overlays) paths = WriteOverlayFigures(runs, &batch);
  for (size_t i = 0; i < cfgs.size(); ++i) {
    if (outs[i]->log.ticks.empty() || !cfgs[i]->report.run_figures) continue;
    for (bool speeds : {false, true})
      paths.push_back(
          WriteJointFigure(name, *cfgs[i], *outs[i], speeds, &batch));
    if (cfgs[i]->robot.task_space == model::TaskSpace::kXY)
      paths.push_back(WritePathFigure(name, *cfgs[i], *outs[i], &batch));
    else
      paths.push_back(WriteTrajectoryFigure(name, *cfgs[i], *outs[i], &batch));
  }
  report::DrawPlots(dir.string(), batch.stems);
  return paths;
}

}  // namespace mfstudy::study
