#pragma once

// The pieces the study's pages are made of, one file per section:
// page_format.cc (escaping, numbers, the style), front_section.cc (the
// study at a glance), case_section.cc (a case: paper table, runs, figures),
// kf_segments_section.cc (online estimation of k_f), sweep_section.cc (a
// swept case), index_page.cc and compare_page.cc (the two pages).

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "study/run/run_outcome.h"

namespace mfstudy::study::page {

std::string Escape(const std::string& s);
/// A value as the page shows it: "–" for null (or a number not finite),
/// yes/no, integers as they are, other numbers to 4 significant digits.
std::string Format(const nlohmann::json& v);
template <class T>
std::string Format(const std::optional<T>& v) {
  return v ? Format(nlohmann::json(*v)) : Format(nlohmann::json());
}
/// The joined texts of a list of strings (a run's reasons, say).
std::string Join(const std::vector<std::string>& texts,
                 const std::string& separator);

/// The operating system and machine the page was written on.
std::string Machine();
/// The pages' inline style sheet.
extern const char* const kStyle;

/// The cases (runs of a case) in the study file's order: results.json's
/// `case_order` (a case's `run_order`), as JSON objects keep none.
std::vector<std::string> CaseOrder(const nlohmann::json& results);
std::vector<std::string> RunOrder(const nlohmann::json& case_results);
/// A case's runs, each read as a RunResult, by name.
CaseResults ReadCaseResults(const nlohmann::json& case_results);

/// A run's link on the front page: to its reasons in its case.
std::string RunLink(const std::string& name);
/// The runs not ok by what went wrong (results.json `not_ok_by_reason`).
void WriteNotOkGroups(const nlohmann::json& groups, std::ostream& out);

/// The page's head, the study's front and the list of cases.
void WriteHead(const nlohmann::json& results, std::ostream& out);
/// One case's section.
void WriteCase(const std::string& name, const nlohmann::json& case_results,
               std::ostream& out);
/// Whether some run of the case has stiffness segments, and their section.
bool HasKfSegments(const CaseResults& runs);
void WriteKfSegments(const nlohmann::json& case_results,
                     const CaseResults& runs, std::ostream& out);
/// A swept case as a whole (results.json `sweep_summary`).
void WriteSweep(const std::string& case_name,
                const nlohmann::json& case_results, std::ostream& out);

}  // namespace mfstudy::study::page
