// Tests for the run CSV (study/run/run_log.h): every value round-trips, and a
// value a tick does not have is an empty field, never "nan".
#include "study/run/run_log.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace mfstudy::study {
namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

TEST(RunLogTest, MissingGapsAreEmptyAndValuesRoundTrip) {
  RunLog log;
  log.num_dofs = 2;
  TickRecord r;
  r.q = Eigen::Vector2d(0.1, -1.0 / 3.0);
  r.w = r.dq = r.tau = r.motor = Eigen::Vector2d::Zero();
  r.p_W = Eigen::Vector3d(1, 2, 3);
  r.f_W = Eigen::Vector3d::Zero();
  r.rnn_gap = std::numeric_limits<double>::quiet_NaN();
  r.rnn_gap_bound = std::numeric_limits<double>::quiet_NaN();
  log.ticks = {r, r};
  log.ticks[1].rnn_gap = 2.5e-9;
  log.ticks[1].rnn_gap_bound = 3.5e-9;
  const std::string path = ::testing::TempDir() + "run_log_test.csv";
  WriteRunCsv(log, path);
  std::ifstream in(path);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  const std::vector<std::string> names = SplitCsvLine(header);
  const std::vector<std::string> a = SplitCsvLine(first);
  const std::vector<std::string> b = SplitCsvLine(second);
  ASSERT_EQ(a.size(), names.size());
  ASSERT_EQ(b.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "rnn_gap") {
      EXPECT_EQ(a[i], "");
      EXPECT_EQ(std::stod(b[i]), 2.5e-9);
    }
    if (names[i] == "rnn_gap_bound") {
      EXPECT_EQ(a[i], "");
      EXPECT_EQ(std::stod(b[i]), 3.5e-9);
    }
    if (names[i] == "q2") {
      EXPECT_EQ(std::stod(a[i]), -1.0 / 3.0);
    }
  }
  EXPECT_EQ(first.find("nan"), std::string::npos) << first;
}

// The check that stops a run at its first non-finite tick looks at every
// value of the record, rnn_gap and rnn_gap_bound apart.
TEST(RunLogTest, IsFiniteLooksAtEveryValueButTheGap) {
  TickRecord r;
  r.q = r.w = r.dq = r.tau = r.motor = Eigen::Vector2d::Zero();
  r.p_W = r.f_W = Eigen::Vector3d::Zero();
  r.rnn_gap = r.rnn_gap_bound = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(IsFinite(r));
  const double inf = std::numeric_limits<double>::infinity();
  for (double TickRecord::*v :
       {&TickRecord::t_s, &TickRecord::depth_m, &TickRecord::force_N,
        &TickRecord::force_desired_N, &TickRecord::depth_rate_m_per_s,
        &TickRecord::position_error_m, &TickRecord::force_error_N,
        &TickRecord::normal_force_error_N, &TickRecord::tau_norm_Nm,
        &TickRecord::orientation_error_rad, &TickRecord::kkt_residual,
        &TickRecord::g_max, &TickRecord::damping}) {
    TickRecord bad = r;
    bad.*v = inf;
    EXPECT_FALSE(IsFinite(bad));
  }
  for (Eigen::VectorXd TickRecord::*v :
       {&TickRecord::q, &TickRecord::w, &TickRecord::dq, &TickRecord::tau,
        &TickRecord::motor}) {
    TickRecord bad = r;
    (bad.*v)[1] = std::nan("");
    EXPECT_FALSE(IsFinite(bad));
  }
  TickRecord big = r;
  big.force_N = big.depth_m = 1e308;  // finite, though their sum is not
  EXPECT_TRUE(IsFinite(big));
}

// Every k-th tick and the last one; gzip holds the same bytes as the plain
// file (read back with zlib).
TEST(RunLogTest, EveryKthTickAndGzip) {
  RunLog log;
  log.num_dofs = 1;
  for (int k = 0; k < 11; ++k) {
    TickRecord r;
    r.t_s = k;
    r.q = r.w = r.dq = r.tau = r.motor = Eigen::VectorXd::Zero(1);
    r.p_W = r.f_W = Eigen::Vector3d::Zero();
    r.rnn_gap = r.rnn_gap_bound = 0;
    log.ticks.push_back(r);
  }
  const std::string plain = ::testing::TempDir() + "every.csv",
                    packed = ::testing::TempDir() + "every.csv.gz";
  WriteRunCsv(log, plain, {3, false});
  WriteRunCsv(log, packed, {3, true});
  std::ifstream in(plain, std::ios::binary);
  const std::string text(std::istreambuf_iterator<char>(in), {});
  std::vector<std::string> times;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);  // header
  while (std::getline(lines, line)) times.push_back(SplitCsvLine(line)[0]);
  EXPECT_EQ(times, (std::vector<std::string>{"0", "3", "6", "9", "10"}));
  gzFile gz = gzopen(packed.c_str(), "rb");
  ASSERT_NE(gz, nullptr);
  std::string unpacked;
  char buf[4096];
  int got;
  while ((got = gzread(gz, buf, sizeof buf)) > 0) unpacked.append(buf, got);
  gzclose(gz);
  EXPECT_EQ(unpacked, text);
  // gzip's magic bytes, and smaller than the text.
  std::ifstream raw(packed, std::ios::binary);
  const std::string bytes(std::istreambuf_iterator<char>(raw), {});
  ASSERT_GE(bytes.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 0x1f);
  EXPECT_EQ(static_cast<unsigned char>(bytes[1]), 0x8b);
  EXPECT_LT(bytes.size(), text.size());
}

}  // namespace
}  // namespace mfstudy::study
