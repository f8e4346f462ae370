#include "study/run/run_log.h"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace mfstudy::study {
namespace {

// The shortest text that reads back as the same double (std::to_chars),
// the same on every run, and about six times faster than %.17g. A value
// that does not exist for a tick (rnn_gap where the tick was not solved
// exactly)
// is NaN in the log and an empty field in the file.
void Put(std::string* line, double v) {
  line->push_back(',');
  if (std::isnan(v)) return;
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  line->append(buf, r.ptr);
}

}  // namespace

bool IsFinite(const TickRecord& r) {
  for (const double v :
       {r.t_s, r.depth_m, r.force_N, r.force_desired_N, r.depth_rate_m_per_s,
        r.position_error_m, r.force_error_N, r.normal_force_error_N,
        r.tau_norm_Nm, r.orientation_error_rad, r.kkt_residual, r.g_max,
        r.damping, r.k_f_hat_N_per_m, r.k_f_true_N_per_m, r.k_material,
        r.k_f_offset_hat_N})
    if (!std::isfinite(v)) return false;
  return r.q.allFinite() && r.w.allFinite() && r.dq.allFinite() &&
         r.tau.allFinite() && r.motor.allFinite() && r.p_W.allFinite() &&
         r.f_W.allFinite() && r.link_depths_m.allFinite();
}

// Where the CSV's text goes: a plain file or a gzip stream.
class CsvSink {
 public:
  CsvSink(const std::string& path, bool gzip) : path_(path) {
    if (gzip) {
      gz_ = gzopen(path.c_str(), "wb6");  // zlib's header carries no time
      if (!gz_) throw std::runtime_error(path + ": cannot write");
    } else {
      out_.open(path);
      if (!out_) throw std::runtime_error(path + ": cannot write");
    }
  }
  ~CsvSink() {
    if (gz_) gzclose(gz_);
  }
  void Write(const std::string& text) {
    if (gz_) {
      if (!text.empty() &&
          gzwrite(gz_, text.data(), static_cast<unsigned>(text.size())) <= 0)
        throw std::runtime_error(path_ + ": write failed (disk full?)");
    } else {
      out_ << text;
    }
  }
  // The last buffer is written here: checked after it.
  void Close() {
    if (gz_) {
      const int rc = gzclose(gz_);
      gz_ = nullptr;
      if (rc != Z_OK)
        throw std::runtime_error(path_ + ": write failed (disk full?)");
    } else {
      out_.close();
      if (!out_)
        throw std::runtime_error(path_ + ": write failed (disk full?)");
    }
  }

 private:
  std::string path_;
  std::ofstream out_;
  gzFile gz_{nullptr};
};

namespace {

std::string CsvHeader(int n) {
  std::string header = "t";
  for (const char* group : {"q", "w", "dq"})
    for (int i = 1; i <= n; ++i)
      header += "," + std::string(group) + std::to_string(i);
  header += ",px,py,pz,fx,fy,fz,depth";
  for (const char* group : {"tau", "motor"})
    for (int i = 1; i <= n; ++i)
      header += "," + std::string(group) + std::to_string(i);
  header +=
      ",force,force_desired,depth_rate,position_error,force_error,tau_norm,"
      "solver_status,kkt_residual,"
      "iterations,rnn_gap,rnn_gap_bound,"
      "g_max,damping,orientation_error,normal_force_error,link_depth,"
      "k_f_hat,k_f_hat_sd,k_f_true,k_material,k_f_offset_hat,k_f_status";
  return header + '\n';
}

void AppendCsvRow(const TickRecord& r, int n, std::string* chunk) {
  std::string line;
  char buf[32];
  line.assign(buf, std::to_chars(buf, buf + sizeof buf, r.t_s).ptr);
  for (const Eigen::VectorXd* v : {&r.q, &r.w, &r.dq})
    for (int i = 0; i < n; ++i) Put(&line, (*v)[i]);
  for (int i = 0; i < 3; ++i) Put(&line, r.p_W[i]);
  for (int i = 0; i < 3; ++i) Put(&line, r.f_W[i]);
  Put(&line, r.depth_m);
  for (const Eigen::VectorXd* v : {&r.tau, &r.motor})
    for (int i = 0; i < n; ++i) Put(&line, (*v)[i]);
  Put(&line, r.force_N);
  Put(&line, r.force_desired_N);
  Put(&line, r.depth_rate_m_per_s);
  Put(&line, r.position_error_m);
  Put(&line, r.force_error_N);
  Put(&line, r.tau_norm_Nm);
  line += "," + std::string(control::ToString(r.solver_status));
  Put(&line, r.kkt_residual);
  line += "," + std::to_string(r.iterations);
  Put(&line, r.rnn_gap);
  Put(&line, r.rnn_gap_bound);
  Put(&line, r.g_max);
  Put(&line, r.damping);
  Put(&line, r.orientation_error_rad);
  Put(&line, r.normal_force_error_N);
  Put(&line, r.link_depths_m.size() ? r.link_depths_m.maxCoeff() : 0.0);
  Put(&line, r.k_f_hat_N_per_m);
  Put(&line, r.k_f_hat_sd_N_per_m);
  Put(&line, r.k_f_true_N_per_m);
  Put(&line, r.k_material);
  Put(&line, r.k_f_offset_hat_N);
  line += "," + std::string(control::ToString(r.k_f_status));
  *chunk += line;
  *chunk += '\n';
}

}  // namespace

RunCsvWriter::RunCsvWriter(std::string path, int num_dofs,
                           const CsvOptions& options)
    : path_(std::move(path)), num_dofs_(num_dofs), options_(options) {
  if (options.every_ticks < 1)
    throw std::invalid_argument("CsvOptions::every_ticks must be >= 1");
  Open();
}

RunCsvWriter::~RunCsvWriter() = default;

void RunCsvWriter::Open() {
  sink_.reset();  // a stream of the same path is closed first
  sink_ = std::make_unique<CsvSink>(path_, options_.gzip);
  sink_->Write(CsvHeader(num_dofs_));
  chunk_.clear();
  count_ = 0;
  held_.reset();
}

void RunCsvWriter::Add(const TickRecord& r) {
  // Every k-th tick is written; the others are held until the next, so that
  // the last tick is always written (at Close).
  if (count_++ % options_.every_ticks != 0) {
    held_ = r;
    return;
  }
  held_.reset();
  AppendCsvRow(r, num_dofs_, &chunk_);
  if (chunk_.size() > (1 << 16)) {
    sink_->Write(chunk_);
    chunk_.clear();
  }
}

void RunCsvWriter::Discard() { Open(); }

void RunCsvWriter::Close() {
  if (held_) AppendCsvRow(*held_, num_dofs_, &chunk_);
  held_.reset();
  sink_->Write(chunk_);
  chunk_.clear();
  sink_->Close();
}

namespace {

using nlohmann::json;

// The log's fields, each read and written through one accessor, so the
// encoder and the decoder cannot disagree on a field.
using Scalar = double TickRecord::*;
constexpr std::pair<const char*, Scalar> kScalars[] = {
    {"t_s", &TickRecord::t_s},
    {"depth_m", &TickRecord::depth_m},
    {"force_N", &TickRecord::force_N},
    {"force_desired_N", &TickRecord::force_desired_N},
    {"depth_rate_m_per_s", &TickRecord::depth_rate_m_per_s},
    {"position_error_m", &TickRecord::position_error_m},
    {"force_error_N", &TickRecord::force_error_N},
    {"normal_force_error_N", &TickRecord::normal_force_error_N},
    {"tau_norm_Nm", &TickRecord::tau_norm_Nm},
    {"orientation_error_rad", &TickRecord::orientation_error_rad},
    {"kkt_residual", &TickRecord::kkt_residual},
    {"rnn_gap", &TickRecord::rnn_gap},
    {"rnn_gap_bound", &TickRecord::rnn_gap_bound},
    {"g_max", &TickRecord::g_max},
    {"damping", &TickRecord::damping},
    {"k_f_hat_N_per_m", &TickRecord::k_f_hat_N_per_m},
    {"k_f_hat_sd_N_per_m", &TickRecord::k_f_hat_sd_N_per_m},
    {"k_f_true_N_per_m", &TickRecord::k_f_true_N_per_m},
    {"k_material", &TickRecord::k_material},
    {"k_f_offset_hat_N", &TickRecord::k_f_offset_hat_N},
};
using Vector = Eigen::VectorXd TickRecord::*;
constexpr std::pair<const char*, Vector> kVectors[] = {
    {"q", &TickRecord::q},
    {"w", &TickRecord::w},
    {"dq", &TickRecord::dq},
    {"tau", &TickRecord::tau},
    {"motor", &TickRecord::motor},
    {"link_depths_m", &TickRecord::link_depths_m},
};
using Vector3 = Eigen::Vector3d TickRecord::*;
constexpr std::pair<const char*, Vector3> kVector3s[] = {
    {"p_W", &TickRecord::p_W}, {"f_W", &TickRecord::f_W}};

json::binary_t Bytes(const std::vector<double>& values) {
  std::vector<std::uint8_t> bytes(values.size() * sizeof(double));
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return json::binary_t(std::move(bytes));
}

std::vector<double> Doubles(const json& column, size_t count) {
  if (!column.is_binary() ||
      column.get_binary().size() != count * sizeof(double))
    throw std::runtime_error("run log: a column has the wrong size");
  std::vector<double> values(count);
  if (count) std::memcpy(values.data(), column.get_binary().data(), count * 8);
  return values;
}

}  // namespace

std::vector<std::uint8_t> EncodeRunLog(const RunLog& log) {
  const size_t n = log.ticks.size();
  json j = {{"format", "mfstudy run log 3"},
            {"num_dofs", log.num_dofs},
            {"ticks", n}};
  std::vector<double> column;
  for (const auto& [name, field] : kScalars) {
    column.clear();
    for (const TickRecord& r : log.ticks) column.push_back(r.*field);
    j[name] = Bytes(column);
  }
  for (const auto& [name, field] : kVector3s) {
    column.clear();
    for (const TickRecord& r : log.ticks)
      column.insert(column.end(), (r.*field).data(), (r.*field).data() + 3);
    j[name] = Bytes(column);
  }
  for (const auto& [name, field] : kVectors) {
    const Eigen::Index size = n ? (log.ticks[0].*field).size() : 0;
    column.clear();
    for (const TickRecord& r : log.ticks) {
      if ((r.*field).size() != size)
        throw std::invalid_argument(std::string("run log: ") + name +
                                    " changes size between ticks");
      column.insert(column.end(), (r.*field).data(), (r.*field).data() + size);
    }
    j[std::string(name) + "_size"] = size;
    j[name] = Bytes(column);
  }
  column.clear();
  std::vector<double> iterations, k_f_status;
  for (const TickRecord& r : log.ticks) {
    column.push_back(static_cast<double>(r.solver_status));
    iterations.push_back(r.iterations);
    k_f_status.push_back(static_cast<double>(r.k_f_status));
  }
  j["solver_status"] = Bytes(column);
  j["iterations"] = Bytes(iterations);
  j["k_f_status"] = Bytes(k_f_status);
  return json::to_msgpack(j);
}

RunLog DecodeRunLog(const std::vector<std::uint8_t>& bytes) {
  try {
    const json j = json::from_msgpack(bytes);
    if (j.value("format", "") != "mfstudy run log 3")
      throw std::runtime_error("run log: not an mfstudy run log");
    RunLog log;
    log.num_dofs = j.at("num_dofs").get<int>();
    const size_t n = j.at("ticks").get<size_t>();
    log.ticks.resize(n);
    for (const auto& [name, field] : kScalars) {
      const std::vector<double> v = Doubles(j.at(name), n);
      for (size_t k = 0; k < n; ++k) log.ticks[k].*field = v[k];
    }
    for (const auto& [name, field] : kVector3s) {
      const std::vector<double> v = Doubles(j.at(name), 3 * n);
      for (size_t k = 0; k < n; ++k)
        log.ticks[k].*field = Eigen::Map<const Eigen::Vector3d>(&v[3 * k]);
    }
    for (const auto& [name, field] : kVectors) {
      const size_t size = j.at(std::string(name) + "_size").get<size_t>();
      const std::vector<double> v = Doubles(j.at(name), size * n);
      for (size_t k = 0; k < n; ++k)
        log.ticks[k].*field = Eigen::Map<const Eigen::VectorXd>(
            v.data() + size * k, static_cast<Eigen::Index>(size));
    }
    const std::vector<double> status = Doubles(j.at("solver_status"), n),
                              iterations = Doubles(j.at("iterations"), n),
                              k_f_status = Doubles(j.at("k_f_status"), n);
    for (size_t k = 0; k < n; ++k) {
      if (!(status[k] >= 0 && status[k] < control::kNumSolveStatus))
        throw std::runtime_error("run log: a solver status is out of range");
      if (!(k_f_status[k] >= 0 && k_f_status[k] <= 2))
        throw std::runtime_error(
            "run log: an estimator status is out of range");
      log.ticks[k].k_f_status = static_cast<control::EstimatorStatus>(
          static_cast<int>(k_f_status[k]));
      log.ticks[k].solver_status =
          static_cast<control::SolveStatus>(static_cast<int>(status[k]));
      log.ticks[k].iterations = static_cast<int>(iterations[k]);
    }
    return log;
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("run log: ") + e.what());
  }
}

namespace {

// A chunk of the log file: its size in 8 bytes (little-endian), then an
// EncodeRunLog of its ticks.
void WriteChunk(gzFile gz, const RunLog& chunk, const std::string& path) {
  const std::vector<std::uint8_t> bytes = EncodeRunLog(chunk);
  std::uint8_t size[8];
  for (int i = 0; i < 8; ++i)
    size[i] = static_cast<std::uint8_t>(bytes.size() >> (8 * i));
  if (gzwrite(gz, size, 8) != 8 ||
      (!bytes.empty() &&
       gzwrite(gz, bytes.data(), static_cast<unsigned>(bytes.size())) <= 0))
    throw std::runtime_error(path + ": write failed (disk full?)");
}

}  // namespace

RunLogFileWriter::RunLogFileWriter(std::string path, int num_dofs)
    : path_(std::move(path)) {
  chunk_.num_dofs = num_dofs;
  Open();
}

RunLogFileWriter::~RunLogFileWriter() {
  if (gz_) gzclose(gz_);
}

void RunLogFileWriter::Open() {
  if (gz_) gzclose(gz_);
  // Level 1: the log's doubles barely compress further, and this is on the
  // run's path.
  gz_ = gzopen(path_.c_str(), "wb1");
  if (!gz_) throw std::runtime_error(path_ + ": cannot write");
  chunk_.ticks.clear();
}

void RunLogFileWriter::Add(const TickRecord& r) {
  chunk_.ticks.push_back(r);
  if (chunk_.ticks.size() >= kTicksPerChunk) {
    WriteChunk(gz_, chunk_, path_);
    chunk_.ticks.clear();
  }
}

void RunLogFileWriter::Discard() { Open(); }

void RunLogFileWriter::Close() {
  // Also an empty log has a chunk: its number of joints.
  WriteChunk(gz_, chunk_, path_);
  chunk_.ticks.clear();
  const int rc = gzclose(gz_);
  gz_ = nullptr;
  if (rc != Z_OK)
    throw std::runtime_error(path_ + ": write failed (disk full?)");
}

RunLog ReadRunLogFile(const std::string& path) {
  gzFile gz = gzopen(path.c_str(), "rb");
  if (!gz) throw std::runtime_error(path + ": cannot read");
  RunLog log;
  bool first = true;
  try {
    for (;;) {
      std::uint8_t size_bytes[8];
      const int got = gzread(gz, size_bytes, 8);
      if (got == 0) break;
      if (got != 8) throw std::runtime_error(path + ": damaged run log");
      std::uint64_t size = 0;
      for (int i = 0; i < 8; ++i)
        size |= static_cast<std::uint64_t>(size_bytes[i]) << (8 * i);
      if (size > (std::uint64_t{1} << 31))
        throw std::runtime_error(path + ": damaged run log");
      std::vector<std::uint8_t> bytes(size);
      if (size > 0 && gzread(gz, bytes.data(), static_cast<unsigned>(size)) !=
                          static_cast<int>(size))
        throw std::runtime_error(path + ": damaged run log");
      RunLog chunk = DecodeRunLog(bytes);
      if (first) log.num_dofs = chunk.num_dofs;
      first = false;
      for (TickRecord& r : chunk.ticks) log.ticks.push_back(std::move(r));
    }
  } catch (...) {
    gzclose(gz);
    throw;
  }
  gzclose(gz);
  if (first) throw std::runtime_error(path + ": damaged run log");
  return log;
}

}  // namespace mfstudy::study
