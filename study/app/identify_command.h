#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/contact_law.h"
#include "study/identify/identify.h"

namespace mfstudy::study {

struct IdentifyCommandOptions {
  std::string log_path;
  /// One law, or nullopt for `auto`: all three, the lowest BIC kept.
  std::optional<model::ContactLaw> law;
  std::string out_dir{"out/identify"};
  bool quiet{false};
};

/// The fits of a log already read and identify.json's content (its
/// `source` the log's), nothing written: the one law asked for, or (nullopt,
/// `auto`) every law, the lowest BIC kept as ChooseContactLaw says.
struct IdentifiedLaw {
  std::vector<LawFit> fits;
  /// The fit identify.json reports.
  size_t best{0};
  nlohmann::json json;
};
IdentifiedLaw IdentifyContactLog(const ContactLog& log,
                                 std::optional<model::ContactLaw> law,
                                 bool quiet);

/// `mfstudy identify`: fits the law(s) to the log and writes identify.json and
/// identify_fit.png into out_dir atomically. Returns identify.json's content.
/// @throws std::invalid_argument for a log it cannot use.
nlohmann::json RunIdentify(const IdentifyCommandOptions& options);

}  // namespace mfstudy::study
