#include "study/case_figures.h"

#include <cmath>

#include "model/kinematics.h"
#include "report/plot.h"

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

std::string Write(report::LinePlot plot, const fs::path& dir,
                  const std::string& stem) {
  report::WriteLinePlot(plot, dir.string(), stem);
  return "figures/" + stem + ".png";
}

}  // namespace

std::vector<std::string> WriteCaseFigures(
    const std::string& name, const std::vector<const RunConfig*>& cfgs,
    const std::vector<const RunOutcome*>& outs, const fs::path& dir) {
  std::vector<std::string> paths;
  auto for_runs = [&](const std::function<double(const TickRecord&)>& value) {
    std::vector<report::Series> series;
    for (size_t i = 0; i < cfgs.size(); ++i)
      series.push_back(TimeSeries(cfgs[i]->run_name, *outs[i], value));
    return series;
  };
  {
    report::LinePlot p;
    p.title = name + ": norm of the contact joint torque";
    p.x_label = "t [s]";
    p.y_label = "||{/Symbol t}|| = ||J^T F|| [N m]";
    p.series = for_runs([](const TickRecord& r) { return r.tau_norm_Nm; });
    paths.push_back(Write(p, dir, name + "_tau_norm"));
  }
  {
    report::LinePlot p;
    p.title = name + ": normal contact force";
    p.x_label = "t [s]";
    p.y_label = "normal force [N]";
    p.series = for_runs([](const TickRecord& r) { return r.force_N; });
    p.series.push_back(TimeSeries("F_d", *outs[0], [](const TickRecord& r) {
      return r.force_desired_N;
    }));
    paths.push_back(Write(p, dir, name + "_force"));
  }
  {
    report::LinePlot p;
    p.title = name + ": position error along the surface";
    p.x_label = "t [s]";
    p.y_label = "position error [m]";
    p.log_y = true;
    p.series = for_runs([](const TickRecord& r) {
      return std::max(r.position_error_m, 1e-12);
    });
    paths.push_back(Write(p, dir, name + "_position_error"));
  }
  for (size_t i = 0; i < cfgs.size(); ++i) {
    const RunConfig& cfg = *cfgs[i];
    const RunOutcome& out = *outs[i];
    const int n = out.log.num_dofs;
    if (out.log.ticks.empty()) continue;
    const double t0 = out.log.ticks.front().t_s, t1 = out.log.ticks.back().t_s;
    for (int kind = 0; kind < 2; ++kind) {
      report::LinePlot p;
      p.title = name + " / " + cfg.run_name +
                (kind == 0 ? ": joint angles" : ": joint speeds");
      p.x_label = "t [s]";
      p.y_label = kind == 0 ? "{/Symbol q} [rad]" : "d{/Symbol q}/dt [rad/s]";
      for (int j = 0; j < n; ++j) {
        p.series.push_back(TimeSeries(
            "joint " + std::to_string(j + 1), out,
            [=](const TickRecord& r) { return kind == 0 ? r.q[j] : r.dq[j]; }));
      }
      const Eigen::VectorXd& lo =
          kind == 0 ? cfg.bounds.q_min : cfg.bounds.dq_min;
      const Eigen::VectorXd& hi =
          kind == 0 ? cfg.bounds.q_max : cfg.bounds.dq_max;
      p.series.push_back(Constant("lower limit", t0, t1, lo.minCoeff()));
      p.series.push_back(Constant("upper limit", t0, t1, hi.maxCoeff()));
      p.dashed_tail = 2;
      paths.push_back(Write(p, dir,
                            name + "_" + cfg.run_name +
                                (kind == 0 ? "_joints" : "_joint_speeds")));
    }
    if (cfg.robot.task_space != model::TaskSpace::kXY) continue;
    // Fig. 4(a) style: the tool path and the arm at six instants.
    const model::RobotModel robot = model::RobotModel::LoadUrdf(
        cfg.robot.urdf_path, cfg.robot.tool_link, cfg.robot.task_space);
    report::LinePlot p;
    p.title = name + " / " + cfg.run_name + ": tool path and arm poses";
    p.x_label = "x [m]";
    p.y_label = "y [m]";
    p.equal_axes = true;
    p.series.push_back(TimeSeries(
        "tool path", out, [](const TickRecord& r) { return r.p_W.y(); }));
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
    report::Series surface{"surface", {}, {}};
    if (cfg.surface.type == "cylinder") {
      for (int a = 0; a <= 90; ++a) {
        const double phi = 2 * M_PI * a / 90;
        surface.x.push_back(cfg.surface.cylinder.center_W.x() +
                            cfg.surface.cylinder.radius_m * std::cos(phi));
        surface.y.push_back(cfg.surface.cylinder.center_W.y() +
                            cfg.surface.cylinder.radius_m * std::sin(phi));
      }
    } else if (cfg.surface.type == "plane") {
      // The plane's trace in the x-y plane, across the arm's reach.
      const Eigen::Vector3d n_W = cfg.surface.plane.normal_W.normalized(),
                            c = cfg.surface.plane.point_W;
      const Eigen::Vector3d t(-n_W.y(), n_W.x(), 0);
      for (double s : {-0.5, 0.5}) {
        surface.x.push_back(c.x() + s * t.x());
        surface.y.push_back(c.y() + s * t.y());
      }
    }
    p.series.push_back(std::move(surface));
    paths.push_back(Write(p, dir, name + "_" + cfg.run_name + "_path"));
  }
  return paths;
}

}  // namespace mfstudy::study
