#pragma once

// What the tests of a whole shipped study share: its runs simulated two at a
// time, and the number and status formats of the tables they check in docs/.

#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "study/config/config.h"
#include "study/run/runner.h"

namespace mfstudy::study {

struct SimulatedRun {
  RunConfig config;
  RunOutcome outcome;
};

/// A shipped study's runs by "CASE/RUN", and those keys in study order.
struct SimulatedStudy {
  std::vector<std::string> order;
  std::map<std::string, SimulatedRun> runs;
  const SimulatedRun& Get(const std::string& key) const { return runs.at(key); }
};

/// Every run of data/studies/`file`, simulated on two threads, without the
/// exact certificate or a CSV (no documented table reads them).
inline SimulatedStudy SimulateShippedStudy(const std::string& file) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/" + file);
  std::vector<SimulatedRun> results(study.runs.size());
  for (size_t i = 0; i < study.runs.size(); ++i) {
    results[i].config = study.runs[i];
    results[i].config.controller.certify = false;
    results[i].config.log.csv = false;
  }
  auto work = [&](size_t first) {
    for (size_t i = first; i < results.size(); i += 2)
      results[i].outcome = SimulateRun(results[i].config);
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  SimulatedStudy out;
  for (SimulatedRun& r : results) {
    out.order.push_back(r.config.case_name + "/" + r.config.run_name);
    out.runs[out.order.back()] = std::move(r);
  }
  return out;
}

/// A table's number, printf-formatted.
inline std::string FormatNumber(double x, const char* format = "%.3g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

/// A run's status with the kinds of its reasons, each once: "degraded
/// (joint_velocity, servo_tracking)".
inline std::string StatusWithKinds(const RunOutcome& o) {
  std::string status(ToString(o.status)), kinds;
  for (const ReasonTag& t : o.reason_kinds)
    if (kinds.find(ToString(t.kind)) == std::string::npos)
      kinds += (kinds.empty() ? "" : ", ") + std::string(ToString(t.kind));
  return kinds.empty() ? status : status + " (" + kinds + ")";
}

}  // namespace mfstudy::study
