// Tests for study/page/html_page.h in a real browser: headless Chromium opens a
// study's index.html from file://; every image must have loaded
// (naturalWidth > 0), be shown at least 600 px wide and carry a caption, the
// summary must come before the cases, every local link must resolve, and a
// screenshot is taken.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "tests/test_utilities.h"

namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string Capture(const std::string& cmd) {
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  if (!pipe) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  pclose(pipe);
  return out;
}

const char* kChromium =
    "chromium --headless --no-sandbox --disable-gpu "
    "--disable-background-networking "
    "--disable-component-update --disable-sync --no-first-run";

// A short copy of the paper study's first case, run into dir/out; `extra`
// runs and paper figures are added to the case.
fs::path RunStudy(const fs::path& dir, const nlohmann::json& sweep,
                  const nlohmann::json& extra_runs = nlohmann::json::array(),
                  const nlohmann::json& extra_paper = nlohmann::json::array()) {
  nlohmann::json study = nlohmann::json::parse(
      Slurp(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json"));
  study["cases"] = nlohmann::json::array({study["cases"][0]});
  nlohmann::json& c = study["cases"][0];
  c["robot"]["urdf"] =
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/planar4.urdf";
  c["duration_s"] = 1.0;
  c["settle_s"] = 0.5;
  if (!sweep.is_null()) {
    c.erase("paper");
    c["sweep"] = sweep;
  }
  for (const nlohmann::json& r : extra_runs) c["runs"].push_back(r);
  for (const nlohmann::json& p : extra_paper) c["paper"].push_back(p);
  std::ofstream(dir / "s.json") << study.dump();
  const fs::path out = dir / "out";
  EXPECT_EQ(
      std::system((std::string(MFSTUDY_BINARY) + " run " +
                   (dir / "s.json").string() + " --out " + out.string() + " -q")
                      .c_str()),
      0);
  return out;
}

// What a reader of out/index.html sees in Chromium; returns the images.
int CheckPage(const fs::path& dir, const fs::path& out) {
  // The page itself, plus a script that records what a reader sees once it
  // has loaded: every image loaded and shown at least 600 px wide (its text
  // readable), every image in a figure with a caption, the summary above the
  // first case's section.
  std::string html = Slurp(out / "index.html");
  // Lazily loaded images (a sweep's many figures) are loaded at once here,
  // so that the load event waits for them too.
  const std::string probe = R"(<script>
for (const i of document.images) i.loading = 'eager';
window.addEventListener('load', () => {
  const bad = [];
  const images = [...document.images];
  for (const i of images) {
    const src = i.getAttribute('src');
    if (!(i.complete && i.naturalWidth > 0)) bad.push('unloaded:' + src);
    if (i.getBoundingClientRect().width < 600) bad.push('narrow:' + src);
    const f = i.closest('figure');
    const c = f && f.querySelector('figcaption');
    if (!c || c.textContent.trim().length < 10) bad.push('uncaptioned:' + src);
  }
  const summary = document.querySelector('.summary');
  const firstCase = document.querySelector('section.case');
  if (!summary || !/runs/.test(summary.textContent)) bad.push('no-summary');
  else if (firstCase && !(summary.compareDocumentPosition(firstCase) &
                          Node.DOCUMENT_POSITION_FOLLOWING))
    bad.push('summary-below-cases');
  // The front's groups of runs not ok hold each such run once.
  if (summary) {
    let grouped = 0;
    for (const g of summary.querySelectorAll('.reason-group'))
      grouped += Number(g.dataset.runs);
    if (grouped !== Number(summary.dataset.notOk))
      bad.push('groups:' + grouped + '-of-' + summary.dataset.notOk);
  }
  // A line about the paper only where a case was compared with it.
  const compared = document.querySelector(
      'td.reproduced, td.deviates, td.not_comparable') !== null;
  const text = [...document.body.children]
                   .filter((e) => e.tagName !== 'SCRIPT')
                   .map((e) => e.textContent)
                   .join(' ');
  if (/Against the paper/.test(text) !== compared)
    bad.push('paper-line');
  if ((document.querySelector('.paper-not-ok') !== null) && !compared)
    bad.push('paper-not-ok-without-paper');
  document.body.setAttribute('data-check', bad.length ? 'BAD ' + bad.join(' ')
                                                      : 'IMAGES-OK ' + images.length);
});
</script></body>)";
  html.replace(html.rfind("</body>"), 7, probe);
  std::ofstream(out / "check.html") << html;
  const std::string profile = (dir / "profile").string();
  const std::string dom =
      Capture(std::string(kChromium) + " --user-data-dir=" + profile +
              " --window-size=1400,1800 --virtual-time-budget=10000 "
              "--dump-dom file://" +
              (out / "check.html").string() + " 2>/dev/null");
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("data-check=\"([^\"]*)\""))) {
    ADD_FAILURE() << dom.substr(0, 500);
    return 0;
  }
  EXPECT_EQ(m[1].str().rfind("IMAGES-OK", 0), 0u) << m[1];
  const int images = std::stoi(m[1].str().substr(10));
  // Local links resolve (relative, inside the output folder).
  const std::string page = Slurp(out / "index.html");
  const std::regex link("(?:href|src)=\"([^\"#][^\"]*)\"");
  int links = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), link);
       it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    EXPECT_EQ(target.find("://"), std::string::npos) << target;
    EXPECT_TRUE(fs::exists(out / target)) << target;
    ++links;
  }
  EXPECT_GT(links, images);
  // And a screenshot, as a reader would see the page.
  const fs::path shot = dir / "index.png";
  std::system((std::string(kChromium) + " --user-data-dir=" + profile +
               " --window-size=1400,1800 --screenshot=" + shot.string() +
               " file://" + (out / "index.html").string() + " >/dev/null 2>&1")
                  .c_str());
  EXPECT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::exists(shot) ? fs::file_size(shot) : 0, 10000u);
  return images;
}

fs::path FreshDir(const std::string& name) {
  const fs::path dir = mfstudy::testing::UniqueTempDir(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(PageBrowserTest, EveryImageLoadsAndEveryLinkResolves) {
  ASSERT_EQ(std::system("command -v chromium >/dev/null"), 0)
      << "Debian's chromium is needed (scripts/deps.sh installs it)";
  const fs::path dir = FreshDir("mfstudy_browser_test");
  // Two runs too short to touch the surface: one the paper block expects
  // to be so, one it does not; and an expected degradation of rnn, which
  // does not happen.
  const nlohmann::json short_run = {{"duration_s", 0.3}, {"settle_s", 0.1}};
  nlohmann::json expected = short_run, unexpected = short_run;
  expected["name"] = "short_expected";
  unexpected["name"] = "short_unexpected";
  const fs::path out = RunStudy(
      dir, nlohmann::json(), {expected, unexpected},
      {{{"figure", "short_expected never touches"},
        {"source", "a test"},
        {"paper", "degraded"},
        {"ours", "status(short_expected)"},
        {"reasons", {"never_touched"}}},
       {{"figure", "rnn degraded"},
        {"source", "a test"},
        {"paper", "degraded"},
        {"ours", "status(rnn)"}}});
  // Figures, frames and animations of one case.
  EXPECT_GE(CheckPage(dir, out), 10);
  const nlohmann::json results =
      nlohmann::json::parse(Slurp(out / "results.json"));
  const nlohmann::json& summary = results["summary"];
  EXPECT_EQ(summary["not_ok_unexpected"],
            nlohmann::json::array({"planar_fixed_point/short_unexpected"}));
  ASSERT_EQ(summary["not_ok_as_the_paper_shows"].size(), 1u);
  EXPECT_EQ(summary["not_ok_as_the_paper_shows"][0]["run"],
            "planar_fixed_point/short_expected");
  EXPECT_NE(summary["deviating"].dump().find("rnn degraded"), std::string::npos)
      << summary.dump();
  const std::string page = Slurp(out / "index.html");
  EXPECT_NE(page.find("1 runs not <code>ok</code> as the paper shows, <b>1 "
                      "unexpected</b>"),
            std::string::npos);
  EXPECT_NE(page.find("<b>never touched the surface</b>: 2 runs"),
            std::string::npos);
}

// `mfstudy run STUDY ARGS --out dir/NAME -q`: the output folder.
fs::path RunShippedStudy(const fs::path& dir, const std::string& study,
                         const std::string& args, const std::string& name) {
  const fs::path out = dir / name;
  EXPECT_EQ(std::system((std::string(MFSTUDY_BINARY) + " run " +
                         std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/" +
                         study + " " + args + " --out " + out.string() +
                         " -q -j 2 >/dev/null 2>&1")
                            .c_str()),
            0);
  return out;
}

// The shipped studies' pages as a reader opens them: the paper study's
// front sorts its runs not ok into those the paper shows and the
// unexpected, every one of them once (results.json's summary says which);
// the robustness study's (a fifth of each scenario's first runs) groups its
// runs not ok by reason and says nothing of a paper. CheckPage checks in
// the browser that the groups hold each run not ok once and that the paper
// line is there exactly when a case was compared.
TEST(PageBrowserTest, ThePaperAndRobustnessPagesOpenWithTheirFronts) {
  ASSERT_EQ(std::system("command -v chromium >/dev/null"), 0);
  const fs::path dir = FreshDir("mfstudy_browser_shipped_test");
  const fs::path paper = RunShippedStudy(dir, "paper.json", "", "paper");
  CheckPage(dir, paper);
  const nlohmann::json results =
      nlohmann::json::parse(Slurp(paper / "results.json"));
  const nlohmann::json& summary = results["summary"];
  size_t not_ok = 0;
  for (const auto& c : results["cases"].items())
    for (const auto& r : c.value()["runs"].items())
      not_ok += r.value()["status"] != "ok";
  EXPECT_GT(not_ok, 0u);
  EXPECT_EQ(summary["not_ok_as_the_paper_shows"].size() +
                summary["not_ok_unexpected"].size(),
            not_ok);
  const std::string page = Slurp(paper / "index.html");
  EXPECT_NE(page.find(std::to_string(
                          summary["not_ok_as_the_paper_shows"].size()) +
                      " runs not <code>ok</code> as the paper shows, <b>" +
                      std::to_string(summary["not_ok_unexpected"].size()) +
                      " unexpected</b>"),
            std::string::npos);
  const fs::path robust = RunShippedStudy(
      dir, "robustness.json", "--only '*/*-r00[0-4]'", "robustness");
  CheckPage(dir, robust);
  const std::string robust_page = Slurp(robust / "index.html");
  EXPECT_NE(robust_page.find("by reason (each run under its first reason)"),
            std::string::npos);
  EXPECT_EQ(robust_page.find("as the paper shows"), std::string::npos);
}

// A large sweep's page: its summary, its figures (lazily loaded), every run
// in a folded table, its runs not ok with links to their configs.
TEST(PageBrowserTest, ALargeSweepsPage) {
  ASSERT_EQ(std::system("command -v chromium >/dev/null"), 0);
  const fs::path dir = FreshDir("mfstudy_browser_sweep_test");
  const fs::path out = RunStudy(
      dir,
      {{"random",
        {{"n", 10},
         {"seed", 4},
         {"keys",
          {{"gains.k", {{"uniform", {2, 12}}}},
           {"plant.stiffness_N_per_m", {{"log_uniform", {300, 30000}}}}}}}}});
  // Three distributions, three measures against each of two keys.
  EXPECT_EQ(CheckPage(dir, out), 9);
  const std::string page = Slurp(out / "index.html");
  EXPECT_NE(page.find("<h3>The sweep</h3>"), std::string::npos);
  EXPECT_NE(page.find("<details><summary>Every run (20)"), std::string::npos);
  EXPECT_EQ(page.find("Against the paper"), std::string::npos);
}

}  // namespace
