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

// A whole log written as a run writes it, record by record.
void WriteRunCsv(const RunLog& log, const std::string& path,
                 const LogConfig& options = {}) {
  RunCsvWriter writer(path, log.num_dofs, options);
  for (const TickRecord& r : log.ticks) writer.Add(r);
  writer.Close();
}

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
  r.omega = r.dq = r.tau = r.motor = Eigen::Vector2d::Zero();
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
  r.q = r.omega = r.dq = r.tau = r.motor = Eigen::Vector2d::Zero();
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
       {&TickRecord::q, &TickRecord::omega, &TickRecord::dq, &TickRecord::tau,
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
    r.q = r.omega = r.dq = r.tau = r.motor = Eigen::VectorXd::Zero(1);
    r.p_W = r.f_W = Eigen::Vector3d::Zero();
    r.rnn_gap = r.rnn_gap_bound = 0;
    log.ticks.push_back(r);
  }
  const std::string plain = ::testing::TempDir() + "every.csv",
                    packed = ::testing::TempDir() + "every.csv.gz";
  WriteRunCsv(log, plain, {true, 3, false});
  WriteRunCsv(log, packed, {true, 3, true});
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

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The run cache's encoding gives the log back bit for bit: the CSV written
// from the decoded log (every field, shortest round-trip text) equals the
// original's, and the fields the CSV summarises or leaves empty (each link's
// depth, NaN gaps) come back too. Damaged bytes are an error, not a log.
TEST(RunLogTest, EncodedLogsDecodeBitForBit) {
  RunLog log;
  log.num_dofs = 3;
  std::uint64_t state = 12345;
  auto next = [&state] {  // values of every magnitude and sign
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return std::ldexp(static_cast<double>(state >> 11), -53) *
           std::pow(10.0, static_cast<int>(state % 13) - 6) *
           ((state >> 3) % 2 ? 1 : -1);
  };
  auto vec = [&](int n) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = next();
    return v;
  };
  for (int k = 0; k < 257; ++k) {
    TickRecord r;
    r.t_s = 1e-3 * k;
    r.q = vec(3), r.omega = vec(3), r.dq = vec(3), r.tau = vec(3),
    r.motor = vec(3);
    r.p_W = vec(3), r.f_W = vec(3);
    r.link_depths_m = vec(2);
    for (double* v :
         {&r.depth_m, &r.force_N, &r.force_desired_N, &r.depth_rate_m_per_s,
          &r.position_error_m, &r.force_error_N, &r.normal_force_error_N,
          &r.tau_norm_Nm, &r.orientation_error_rad, &r.kkt_residual, &r.rnn_gap,
          &r.rnn_gap_bound, &r.g_max, &r.damping, &r.k_f_hat_N_per_m,
          &r.k_f_hat_sd_N_per_m, &r.k_f_true_N_per_m, &r.k_material,
          &r.k_f_offset_hat_N})
      *v = next();
    if (k % 3 == 0) r.rnn_gap = std::numeric_limits<double>::quiet_NaN();
    r.solver_status =
        static_cast<control::SolveStatus>(k % control::kNumSolveStatus);
    r.k_f_status = static_cast<control::EstimatorStatus>(k % 3);
    r.iterations = 7 * k;
    log.ticks.push_back(r);
  }
  const RunLog back = DecodeRunLog(EncodeRunLog(log));
  ASSERT_EQ(back.num_dofs, 3);
  ASSERT_EQ(back.ticks.size(), log.ticks.size());
  const std::string a = ::testing::TempDir() + "encoded_a.csv",
                    b = ::testing::TempDir() + "encoded_b.csv";
  WriteRunCsv(log, a);
  WriteRunCsv(back, b);
  EXPECT_GT(ReadFile(a).size(), 257u * 40 * 10);
  EXPECT_EQ(ReadFile(a), ReadFile(b));
  for (size_t k = 0; k < log.ticks.size(); ++k) {
    EXPECT_EQ(back.ticks[k].link_depths_m, log.ticks[k].link_depths_m);
    EXPECT_EQ(std::isnan(back.ticks[k].rnn_gap), k % 3 == 0);
    EXPECT_EQ(back.ticks[k].iterations, 7 * static_cast<int>(k));
    EXPECT_EQ(back.ticks[k].k_f_status, log.ticks[k].k_f_status);
  }
  EXPECT_TRUE(DecodeRunLog(EncodeRunLog(RunLog{})).ticks.empty());
  std::vector<std::uint8_t> bytes = EncodeRunLog(log);
  bytes.resize(bytes.size() / 2);
  EXPECT_THROW(DecodeRunLog(bytes), std::runtime_error);
  EXPECT_THROW(DecodeRunLog({1, 2, 3}), std::runtime_error);
}

// The log file a run writes as it goes reads back as the log, over several
// chunks and for an empty log; Discard starts it again; a damaged file is an
// error. The CSV writer's Discard keeps only the header; the last tick is
// kept whatever every_ticks.
TEST(RunLogTest, LogFilesAndCsvsWrittenAsTheRunGoes) {
  RunLog log;
  log.num_dofs = 2;
  for (int k = 0;
       k < 2 * static_cast<int>(RunLogFileWriter::kTicksPerChunk) + 5; ++k) {
    TickRecord r;
    r.t_s = 1e-3 * k;
    r.q = r.omega = r.dq = r.tau = r.motor =
        Eigen::VectorXd::Constant(2, 0.5 * k);
    r.p_W = r.f_W = Eigen::Vector3d::Constant(-k);
    r.link_depths_m = Eigen::VectorXd::Constant(1, 1e-6 * k);
    r.rnn_gap = std::numeric_limits<double>::quiet_NaN();
    log.ticks.push_back(r);
  }
  const std::string file = ::testing::TempDir() + "streamed.log.gz";
  {
    RunLogFileWriter w(file, 2);
    for (int k = 0; k < 10; ++k) w.Add(log.ticks[k]);
    w.Discard();
    for (const TickRecord& r : log.ticks) w.Add(r);
    w.Close();
  }
  const RunLog back = ReadRunLogFile(file);
  EXPECT_EQ(back.num_dofs, 2);
  ASSERT_EQ(back.ticks.size(), log.ticks.size());
  const std::string a = ::testing::TempDir() + "streamed_a.csv",
                    b = ::testing::TempDir() + "streamed_b.csv";
  WriteRunCsv(log, a);
  WriteRunCsv(back, b);
  EXPECT_EQ(ReadFile(a), ReadFile(b));
  {
    RunLogFileWriter w(file, 3);
    w.Close();
  }
  EXPECT_EQ(ReadRunLogFile(file).num_dofs, 3);
  EXPECT_TRUE(ReadRunLogFile(file).ticks.empty());
  std::ofstream(file) << "not a log";
  EXPECT_THROW(ReadRunLogFile(file), std::runtime_error);
  // CSV: a discarded start, then every 4th tick of 10 and the last.
  const std::string csv = ::testing::TempDir() + "streamed.csv";
  RunCsvWriter w(csv, 2, {true, 4, false});
  w.Add(log.ticks[100]);
  w.Discard();
  for (int k = 0; k < 10; ++k) w.Add(log.ticks[k]);
  w.Close();
  std::istringstream lines(ReadFile(csv));
  std::string line;
  std::vector<std::string> times;
  std::getline(lines, line);  // header
  while (std::getline(lines, line)) times.push_back(SplitCsvLine(line)[0]);
  EXPECT_EQ(times,
            (std::vector<std::string>{"0", "0.004", "0.008",
                                      "0.009000000000000001"}));  // 9 * 1e-3
}

// docs/outputs.md's column table is the CSV's: its columns, expanded for two
// joints, are the header a run's CSV has, and its units the table's.
TEST(RunLogTest, TheDocumentedColumnsAreTheCsvs) {
  std::ifstream docs(std::string(MFSTUDY_SOURCE_DIR) + "/docs/outputs.md");
  ASSERT_TRUE(docs);
  std::string line;
  while (std::getline(docs, line) && line != "| column | unit | meaning |") {
  }
  std::getline(docs, line);  // | --- | --- | --- |
  std::vector<std::string> header, units;
  while (std::getline(docs, line) && line.rfind("| `", 0) == 0) {
    // | `name` or `a, b, c` or `q1..qn` | unit | meaning |: the first two
    // cells hold no '|'.
    const size_t end = line.find('|', 1), unit_end = line.find('|', end + 1);
    std::string name, unit = line.substr(end + 1, unit_end - end - 1);
    for (char c : line.substr(1, end - 1))
      if (c != '`' && c != ' ') name += c;
    unit.erase(0, unit.find_first_not_of(' '));
    unit.erase(unit.find_last_not_of(' ') + 1);
    units.push_back(unit);
    if (const size_t dots = name.find("1.."); dots != std::string::npos) {
      for (const char* i : {"1", "2"})
        header.push_back(name.substr(0, dots) + i);
    } else {
      std::istringstream parts(name);
      std::string part;
      while (std::getline(parts, part, ',')) header.push_back(part);
    }
  }
  ASSERT_FALSE(header.empty()) << "docs/outputs.md has no column table";
  RunLog log;
  log.num_dofs = 2;
  const std::string path = ::testing::TempDir() + "columns.csv";
  WriteRunCsv(log, path);
  std::ifstream csv(path);
  std::getline(csv, line);
  EXPECT_EQ(SplitCsvLine(line), header);
  std::vector<std::string> table_units;
  for (const TickColumn& c : TickColumns()) table_units.emplace_back(c.unit);
  EXPECT_EQ(units, table_units);
}

}  // namespace
}  // namespace mfstudy::study
