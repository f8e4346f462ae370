// Tests for study/page/html_page.h on hand-written results: the page's front
// (cases and runs by status, each run that is not ok with its reasons) and a
// caption under every image, naming the paper's figure where the case has
// one.
#include "study/page/html_page.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "study/run/run_outcome.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

// A run's results entry as the driver writes it: its RunResult, its files.
json MakeRun(RunStatus status, const std::vector<std::string>& reasons,
             const std::string& config) {
  RunResult r;
  r.status = status;
  r.message.clear();
  r.reasons = reasons;
  for (size_t i = 0; i < reasons.size(); ++i)
    r.reason_kinds.push_back({ReasonKind::kLinkInSurface, 0.1, "m"});
  json run = ToJson(r);
  run["config"] = config;
  return run;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + 1))
    ++n;
  return n;
}

TEST(HtmlPageTest, FrontSummaryAndCaptions) {
  json run_ok = MakeRun(RunStatus::kOk, {}, "config/c/a.json");
  run_ok["csv"] = "runs/c/a.csv";
  json run_bad = MakeRun(RunStatus::kDegraded,
                         {"link forearm went up to 0.1 m into the surface"},
                         "config/c/a.json");
  run_bad["sweep"] = {{"gains.k", 8}};
  run_bad["plant"] = {{"tracking", "servo"},
                      {"servo", "pi_velocity"},
                      {"rate_hz", 1000},
                      {"bandwidth_hz", 40},
                      {"integrator", "semi_explicit_euler"},
                      {"command_delay_ticks", 1},
                      {"measurement_delay_ticks", 0},
                      {"jitter_s", 0},
                      {"force_cutoff_hz", 30}};
  const json results = {
      {"study", "s"},
      {"case_order", {"c"}},
      {"cases",
       {{"c",
         {{"run_order", {"a", "b"}},
          {"runs", {{"a", run_ok}, {"b", run_bad}}},
          {"comparison",
           {{{"figure", "x"},
             {"paper", 1},
             {"ours", 1},
             {"deviation", 0},
             {"band", 0.1},
             {"verdict", "reproduced"},
             {"source", "Fig. 6, Sec. V-D"}}}},
          {"figures", {"figures/c_tau_norm.png", "figures/c_b_joints.png"}},
          {"frames", {"frames/c_a_0_t1.0s.png", "frames/c_a.gif"}}}}}}};
  const std::string path = ::testing::TempDir() + "html_page_test.html";
  WriteIndexHtml(results, path);
  std::ifstream in(path);
  const std::string html(std::istreambuf_iterator<char>(in), {});
  EXPECT_NE(html.find("<b>Summary:</b> 1 cases, 2 runs: 1 degraded, 1 ok."),
            std::string::npos);
  EXPECT_NE(
      html.find("<a href=\"#c/b\">c/b</a>: degraded (link forearm went up "
                "to 0.1 m into the surface)"),
      std::string::npos);
  // In the case, the status links to the reasons listed under the runs'
  // table.
  EXPECT_NE(html.find("degraded <a href=\"#c/b\">(why)</a>"),
            std::string::npos);
  const size_t why = html.find(
      "<li id=\"c/b\"><b>b</b> degraded:<ul><li>link "
      "forearm went up to 0.1 m into the surface</li>");
  EXPECT_NE(why, std::string::npos);
  EXPECT_GT(why,
            html.find("</table>", html.find("<th>run</th><th>status</th>")));
  // A swept run's values under its name, and its plant in words; the run on
  // prescribed joints (no plant block) names none.
  EXPECT_NE(html.find("<br><small>gains.k = 8</small>"), std::string::npos);
  EXPECT_NE(html.find("<br><small>plant: pi_velocity servo at 1000 Hz, "
                      "bandwidth 40 Hz, semi_explicit_euler; delay 1 + 0 "
                      "ticks; force filter 30 Hz</small>"),
            std::string::npos);
  EXPECT_EQ(Count(html, "plant: "), 1u);
  // The summary comes before the first case.
  EXPECT_LT(html.find("Summary:"),
            html.find("<section class=\"case\" id=\"c\">"));
  EXPECT_EQ(Count(html, "<img "), 4u);
  EXPECT_EQ(Count(html, "<figcaption>"), 4u);
  EXPECT_NE(html.find("every run of the case (the paper: Fig. 6)"),
            std::string::npos);
  EXPECT_NE(html.find("b: joint angles with their limits"), std::string::npos);
  EXPECT_NE(html.find("a: the arm, the tool's path"), std::string::npos);
  // The frames under one heading per run.
  EXPECT_NE(html.find("<h4>a</h4>"), std::string::npos);
  EXPECT_EQ(html.find("<h4>b</h4>"), std::string::npos);  // b has no frames
}

// A swept case's summary on the page: the groups' counts, each run past a
// joint bound under its explanation (the unexplained open), the torque
// reduction, the runs not ok linking to their configs, the sweep's figures
// with their captions.
TEST(HtmlPageTest, ASweepsSummary) {
  const json run =
      MakeRun(RunStatus::kDegraded, {"why"}, "config/c/rnn-r0.json");
  const json summary = json::parse(R"({
    "runs": 2, "keys": ["gains.k"],
    "status_counts": {"ok": 0, "degraded": 2, "failed": 0},
    "groups": [{"run": "rnn", "runs": 2, "ok": 0, "failed": 0,
                "within_limits": 0, "force_within_band": 1,
                "position_within_band": 2, "kept_contact": 2,
                "force_band_N": 0.5, "position_band_m": 0.005,
                "limit_exceptions": [
                  {"run": "rnn-r0", "explanation": "encoder_error",
                   "detail": "angles past their bounds by at most 1e-05 rad"},
                  {"run": "rnn-r1", "explanation": "unexplained",
                   "detail": "3 ticks past an angle bound"}],
                "limit_exceptions_by_explanation":
                  {"encoder_error": 1, "force_model": 0, "infeasible": 0,
                   "unexplained": 1}}],
    "torque_reduction": {"pairs": 2, "min": 0.1, "median": 0.15, "max": 0.2},
    "failing": [{"run": "rnn-r0", "status": "degraded", "reasons": ["why"],
                 "message": "", "config": "config/c/rnn-r0.json"}]})");
  const json results = {{"study", "s"},
                        {"case_order", {"c"}},
                        {"cases",
                         {{"c",
                           {{"run_order", {"rnn-r0", "rnn-r1"}},
                            {"runs", {{"rnn-r0", run}, {"rnn-r1", run}}},
                            {"sweep_summary", summary},
                            {"sweep_figures",
                             {{{"src", "figures/c_sweep_x_cdf.png"},
                               {"caption", "Distribution of x"}}}}}}}}};
  const std::string path = ::testing::TempDir() + "html_page_sweep.html";
  WriteIndexHtml(results, path);
  std::ifstream in(path);
  const std::string html(std::istreambuf_iterator<char>(in), {});
  for (const char* text :
       {"<h3>The sweep</h3>", "2 runs over <code>gains.k</code>",
        "rnn: 2 runs past a joint bound: 1 encoder_error 1 unexplained.",
        "<details open><summary>1 unexplained</summary>",
        "<details><summary>1 explained</summary>",
        "3 ticks past an angle bound", "median 0.15, from 0.1 to 0.2",
        "<a href=\"config/c/rnn-r0.json\"><code>rnn-r0</code></a> degraded: "
        "why",
        "<figcaption>Distribution of x</figcaption>"})
    EXPECT_NE(html.find(text), std::string::npos) << text;
}

// A case whose runs estimate k_f: one line per run counting the changes it
// recovered from, then a table per segment with the run's numbers.
TEST(HtmlPageTest, OnlineEstimationOfKf) {
  auto segment = [](bool recovered, std::optional<double> after) {
    StiffnessSegment s;
    s.start_s = 5.0;
    s.from_k_material = 1000;
    s.to_k_material = 10000;
    s.force_within_band_after_s = after;
    s.recovered = recovered;
    s.k_f_within_5pct_after_s = after;
    s.offline_fit.status = "converged";
    s.offline_fit.values = OfflineFit::Values{};
    s.offline_fit.values->k_f_N_per_m = 9999.5;
    s.offline_fit.values->relative_error = 5e-5;
    return s;
  };
  auto run = [&](std::vector<StiffnessSegment> segments) {
    RunResult r;
    r.status = RunStatus::kOk;
    r.metrics.k_f_estimate.recovery_band_N = 0.1;
    r.metrics.k_f_estimate.recovery_s = 1.0;
    r.metrics.k_f_estimate.segments = std::move(segments);
    json j = ToJson(r);
    j["config"] = "config/c/run.json";
    return j;
  };
  const json results = {
      {"study", "s"},
      {"case_order", {"c"}},
      {"cases",
       {{"c",
         {{"run_order", {"rls", "fixed"}},
          {"runs",
           {{"rls", run({segment(true, 0.3), segment(true, 0.65)})},
            {"fixed",
             run({segment(true, 0.3), segment(false, std::nullopt)})}}}}}}}};
  const std::string path = ::testing::TempDir() + "html_page_kf.html";
  WriteIndexHtml(results, path);
  std::ifstream in(path);
  const std::string html(std::istreambuf_iterator<char>(in), {});
  for (const char* text :
       {"<h3>Online estimation of k<sub>f</sub></h3>",
        "came within 0.1 N within 1 s",
        "<tr><td>rls</td><td>1 of 1</td><td>0.65</td><td>recovered</td>",
        "<tr><td>fixed</td><td>0 of 1</td><td>never (out of band at the "
        "end)</td><td>recovered</td>",
        "Change 1 at t = 5 s: material 1000 → 1e+04",
        "<tr><td>fixed</td><td>–</td><td>no</td>", "1e+04 (5e-05, converged)"})
    EXPECT_NE(html.find(text), std::string::npos) << text;
}

}  // namespace
}  // namespace mfstudy::study
