#pragma once

#include <stdexcept>

namespace mfstudy::study {

/// A study file that breaks a rule. what() names the file, the key, the
/// offending value and the rule. A bad input: exit code 2.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace mfstudy::study
