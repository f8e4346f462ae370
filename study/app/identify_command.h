#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "model/contact_law.h"

namespace mfstudy::study {

struct IdentifyCommandOptions {
  std::string log_path;
  /// One law, or nullopt for `auto`: all three, the lowest BIC kept.
  std::optional<model::ContactLaw> law;
  std::string out_dir{"out/identify"};
  bool quiet{false};
};

/// `mfstudy identify`: fits the law(s) to the log and writes identify.json and
/// identify_fit.png into out_dir atomically. Returns identify.json's content.
/// @throws std::invalid_argument for a log it cannot use.
nlohmann::json RunIdentify(const IdentifyCommandOptions& options);

}  // namespace mfstudy::study
