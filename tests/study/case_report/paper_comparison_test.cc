// Tests for study/case_report/paper_comparison.h's status figures on
// hand-made runs: a run the paper shows degraded is reproduced when it ends
// so for the reasons the figure lists and no other; an expected degradation
// that does not happen deviates; the summary sorts the runs not ok into
// those the paper shows and the unexpected; the rows read back from their
// JSON as they were written.
#include "study/case_report/paper_comparison.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace mfstudy::study {
namespace {

using nlohmann::json;

PaperEntry StatusFigure(const std::string& run, const std::string& status,
                        std::vector<ReasonKind> reasons) {
  PaperEntry e;
  e.figure = run + " is " + status;
  e.paper = status;
  e.ours.kind = PaperExpression::Kind::kStatus;
  e.ours.args = {run};
  e.reasons = std::move(reasons);
  return e;
}

RunResult StatusRun(RunStatus status, const std::vector<ReasonKind>& kinds) {
  RunResult r;
  r.status = status;
  for (ReasonKind k : kinds) {
    r.reasons.push_back("why");
    r.reason_kinds.push_back({k, 1, ""});
  }
  return r;
}

TEST(PaperComparisonTest, StatusFiguresCompareStatusAndReasons) {
  const CaseResults runs = {
      {"a", StatusRun(RunStatus::kDegraded,
                      {ReasonKind::kJointPosition, ReasonKind::kLostContact})},
      {"b", StatusRun(RunStatus::kOk, {})},
      {"c", StatusRun(RunStatus::kDegraded, {ReasonKind::kInfeasibleTicks})}};
  const PaperSpec spec = {
      StatusFigure("a", "degraded", {ReasonKind::kJointPosition}),
      StatusFigure("a", "degraded",
                   {ReasonKind::kLostContact, ReasonKind::kJointPosition}),
      StatusFigure("b", "degraded", {}), StatusFigure("c", "degraded", {})};
  std::vector<ComparisonRow> rows = ComparePaper(spec, runs);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].verdict, Verdict::kDeviates);
  EXPECT_EQ(rows[0].deviation, "also lost_contact");
  EXPECT_EQ(rows[0].ours_reasons,
            (std::vector<std::string>{"joint_position", "lost_contact"}));
  EXPECT_EQ(rows[1].verdict, Verdict::kReproduced);
  EXPECT_EQ(rows[2].verdict,
            Verdict::kDeviates);  // the degradation did not happen
  EXPECT_EQ(rows[2].deviation, "other status");
  EXPECT_EQ(rows[3].verdict, Verdict::kReproduced);  // no reasons listed: any
  // The rows as results.json has them read back as they were.
  const json written = ToJson(rows);
  EXPECT_EQ(ToJson(ComparisonRowsFromJson(written)), written);
  EXPECT_EQ(written[0]["verdict"], "deviates");
  EXPECT_EQ(written[0]["paper_reasons"], json::array({"joint_position"}));
  const std::vector<CaseComparison> cases = {
      {"k", {"a", "b", "c"}, &runs, rows}};
  const json summary = SummarizeComparisons(cases);
  EXPECT_EQ(summary["reproduced"], 2);
  EXPECT_EQ(summary["deviates"], 2);
  ASSERT_EQ(summary["not_ok_as_the_paper_shows"].size(), 2u);
  EXPECT_EQ(summary["not_ok_as_the_paper_shows"][0]["run"], "k/a");
  EXPECT_EQ(summary["not_ok_as_the_paper_shows"][1]["run"], "k/c");
  EXPECT_TRUE(summary["not_ok_unexpected"].empty());
  // Without the figure that lists both of a's reasons, a is unexpected.
  rows.erase(rows.begin() + 1);
  EXPECT_EQ(SummarizeComparisons(
                {{"k", {"a", "b", "c"}, &runs, rows}})["not_ok_unexpected"],
            json::array({"k/a"}));
}

}  // namespace
}  // namespace mfstudy::study
