#include "study/app/identify_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <vector>

#include "report/plot.h"
#include "study/app/publish.h"
#include "study/identify/identify.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using model::ContactLaw;

// The data and the fitted curve against depth, at most 5000 points of each.
report::LinePlot MakeFitPlot(const ContactLog& log, const LawFit& fit,
                             const std::string& log_path) {
  const std::string law(model::ToString(fit.law));
  report::LinePlot plot;
  // The log's folder too: every case of a study has its own rnn.csv.
  const fs::path path(log_path);
  const std::string name =
      path.has_parent_path() && path.parent_path().has_filename()
          ? (path.parent_path().filename() / path.filename()).string()
          : path.filename().string();
  plot.title = "identify: " + law + " fit of " + name;
  plot.x_label = "depth [m]";
  plot.y_label = "normal force [N]";
  report::Series data{"log", {}, {}}, fitted{"fit (" + law + ")", {}, {}};
  const size_t N = log.force_N.size(), stride = std::max<size_t>(1, N / 5000);
  for (size_t i = 0; i < N; i += stride) {
    data.x.push_back(log.depth_m[i]);
    data.y.push_back(log.force_N[i]);
    fitted.x.push_back(log.depth_m[i]);
    fitted.y.push_back(CalcFittedForce(
        fit, log.depth_m[i],
        log.depth_rate_m_per_s.empty() ? 0.0 : log.depth_rate_m_per_s[i]));
  }
  plot.series = {data, fitted};
  plot.points = {true, false};
  return plot;
}

// Every parameter with its standard error and unit, e.g. "k = 2000 ± 3 N/m".
std::string FormatParameters(const LawFit& fit) {
  const bool hc = fit.law == ContactLaw::kHuntCrossley;
  const std::map<std::string, std::string> units = {
      {"k", hc ? "N/m^n" : "N/m"},
      {"offset", "m"},
      {"c", hc ? "N s/m^(n+1)" : "N s/m"},
      {"n", ""}};
  std::string out;
  for (const char* name : {"k", "offset", "c", "n"}) {
    const auto it = fit.parameters.find(name);
    if (it == fit.parameters.end()) continue;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s = %.6g ± %.3g", name, it->second.first,
                  it->second.second);
    out += (out.empty() ? "" : ", ") + std::string(buf);
    if (!units.at(name).empty()) out += " " + units.at(name);
  }
  return out;
}

}  // namespace

IdentifiedLaw IdentifyContactLog(const ContactLog& log,
                                 std::optional<ContactLaw> law, bool quiet) {
  std::vector<ContactLaw> laws(model::kContactLaws.begin(),
                               model::kContactLaws.end());
  if (law) laws = {*law};
  if (!law && log.depth_rate_m_per_s.empty()) laws = {ContactLaw::kLinear};
  IdentifiedLaw result;
  for (ContactLaw l : laws) {
    if (!quiet)
      std::cerr << "mfstudy identify: fitting " << model::ToString(l) << " to "
                << log.force_N.size() << " samples\n";
    result.fits.push_back(FitContactLaw(log, l, IdentifyOptions{}));
    if (!quiet) std::cerr << "  " << result.fits.back().message << "\n";
  }
  const LawFit& best = ChooseContactLaw(result.fits);
  result.best = static_cast<size_t>(&best - result.fits.data());
  nlohmann::json& out = result.json;
  out["source"] = log.source;
  out["model"] = model::ToString(best.law);
  out["status"] = ToString(best.status);
  if (best.status != LawFit::Status::kConverged) out["message"] = best.message;
  for (const auto& [name, vs] : best.parameters) {
    out["parameters"][name] = {
        {"value", vs.first},
        {"stderr", std::isfinite(vs.second) ? nlohmann::json(vs.second)
                                            : nlohmann::json()}};
  }
  if (best.covariance.size() > 0) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < best.covariance.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index j = 0; j < best.covariance.cols(); ++j)
        row.push_back(best.covariance(i, j));
      rows.push_back(row);
    }
    out["covariance"] = {{"parameters", best.covariance_names},
                         {"matrix", rows}};
  }
  out["rms_N"] = best.rms_N;
  out["samples"] = best.samples;
  out["contact_samples"] = best.contact_samples;
  if (!law) {
    for (const LawFit& f : result.fits)
      out["models"][std::string(model::ToString(f.law))] = {
          {"aic", f.aic}, {"bic", f.bic}, {"rms_N", f.rms_N}};
  }
  return result;
}

nlohmann::json RunIdentify(const IdentifyCommandOptions& options) {
  const fs::path target = ResolveOutputPath(options.out_dir);
  CheckOutputTarget(target);
  const ContactLog log = LoadContactLog(options.log_path);
  const IdentifiedLaw identified =
      IdentifyContactLog(log, options.law, options.quiet);
  const LawFit& best = identified.fits[identified.best];
  nlohmann::json out = identified.json;
  out["source"] = options.log_path;
  const fs::path tmp = MakeStagingDirectory(target);
  try {
    report::WriteLinePlot(MakeFitPlot(log, best, options.log_path),
                          tmp.string(), "identify_fit");
    std::ofstream json_file(tmp / "identify.json");
    json_file << out.dump(2) << "\n";
    json_file.close();
    if (!json_file)
      throw std::runtime_error((tmp / "identify.json").string() +
                               ": write failed (disk full?)");
    PublishDirectory(tmp, target);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  if (!options.quiet && best.status != LawFit::Status::kConverged) {
    std::cerr << "mfstudy identify: " << ToString(best.status) << ": "
              << best.message << "\n";
  }
  if (!options.quiet) {
    std::cerr << "mfstudy identify: " << options.log_path << ": "
              << model::ToString(best.law) << ", " << FormatParameters(best)
              << "; rms " << best.rms_N << " N over " << best.contact_samples
              << " samples in contact (of " << best.samples << "); wrote "
              << (target / "identify.json").string() << "\n";
  }
  return out;
}

}  // namespace mfstudy::study
