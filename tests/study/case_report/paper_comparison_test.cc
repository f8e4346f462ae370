// Tests for study/case_report/paper_comparison.h's status figures on
// hand-made runs: a run the paper shows degraded is reproduced when it ends
// so for the reasons the figure lists and no other; an expected degradation
// that does not happen deviates; the summary sorts the runs not ok into
// those the paper shows and the unexpected.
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

json StatusRunEntry(const std::string& status,
                    const std::vector<std::string>& kinds) {
  json tags = json::array();
  for (const std::string& k : kinds)
    tags.push_back({{"kind", k}, {"worst", 1}, {"unit", ""}});
  return {{"status", status}, {"reason_kinds", tags}};
}

TEST(PaperComparisonTest, StatusFiguresCompareStatusAndReasons) {
  const json runs = {
      {"a", StatusRunEntry("degraded", {"joint_position", "lost_contact"})},
      {"b", StatusRunEntry("ok", {})},
      {"c", StatusRunEntry("degraded", {"infeasible_ticks"})}};
  const PaperSpec spec = {
      StatusFigure("a", "degraded", {ReasonKind::kJointPosition}),
      StatusFigure("a", "degraded",
                   {ReasonKind::kLostContact, ReasonKind::kJointPosition}),
      StatusFigure("b", "degraded", {}), StatusFigure("c", "degraded", {})};
  const json rows = ComparePaper(spec, runs);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["verdict"], "deviates");
  EXPECT_EQ(rows[0]["deviation"], "also lost_contact");
  EXPECT_EQ(rows[0]["ours_reasons"],
            json::array({"joint_position", "lost_contact"}));
  EXPECT_EQ(rows[1]["verdict"], "reproduced");
  EXPECT_EQ(rows[2]["verdict"], "deviates");  // the degradation did not happen
  EXPECT_EQ(rows[2]["deviation"], "other status");
  EXPECT_EQ(rows[3]["verdict"], "reproduced");  // no reasons listed: any
  json results = {
      {"cases",
       {{"k",
         {{"runs", runs},
          {"comparison", rows},
          {"run_order", {"a", "b", "c"}}}},
        {"no_paper", {{"runs", {{"d", StatusRunEntry("degraded", {"x"})}}}}}}}};
  const json summary = SummarizeComparisons(results, {"k", "no_paper"});
  EXPECT_EQ(summary["reproduced"], 2);
  EXPECT_EQ(summary["deviates"], 2);
  ASSERT_EQ(summary["not_ok_as_the_paper_shows"].size(), 2u);
  EXPECT_EQ(summary["not_ok_as_the_paper_shows"][0]["run"], "k/a");
  EXPECT_EQ(summary["not_ok_as_the_paper_shows"][1]["run"], "k/c");
  // A case without a paper block says nothing of the paper.
  EXPECT_TRUE(summary["not_ok_unexpected"].empty());
  // Without the figure that lists both of a's reasons, a is unexpected.
  results["cases"]["k"]["comparison"].erase(1);
  EXPECT_EQ(SummarizeComparisons(results, {"k"})["not_ok_unexpected"],
            json::array({"k/a"}));
}

}  // namespace
}  // namespace mfstudy::study
