#include "study/run/run_log.h"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <type_traits>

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

const std::vector<TickColumn>& TickColumns() {
  using R = TickRecord;
  using F = CsvForm;
  static const std::vector<TickColumn> kColumns = {
      {"t", "t_s", "s", &R::t_s},
      {"q", "q", "rad", &R::q, F::kPerJoint},
      {"omega", "omega", "rad/s", &R::omega, F::kPerJoint},
      {"dq", "dq", "rad/s", &R::dq, F::kPerJoint},
      {"p", "p_W", "m", &R::p_W, F::kXyz},
      {"f", "f_W", "N", &R::f_W, F::kXyz},
      {"depth", "depth_m", "m", &R::depth_m},
      {"tau", "tau", "N m", &R::tau, F::kPerJoint},
      {"motor", "motor", "N m", &R::motor, F::kPerJoint},
      {"force", "force_N", "N", &R::force_N},
      {"force_desired", "force_desired_N", "N", &R::force_desired_N},
      {"depth_rate", "depth_rate_m_per_s", "m/s", &R::depth_rate_m_per_s},
      {"position_error", "position_error_m", "m", &R::position_error_m},
      {"force_error", "force_error_N", "N", &R::force_error_N},
      {"tau_norm", "tau_norm_Nm", "N m", &R::tau_norm_Nm},
      {"solver_status", "solver_status", "", &R::solver_status},
      {"kkt_residual", "kkt_residual", "", &R::kkt_residual},
      {"iterations", "iterations", "", &R::iterations},
      {"rnn_gap", "rnn_gap", "rad/s", &R::rnn_gap, F::kValue, true},
      {"rnn_gap_bound", "rnn_gap_bound", "rad/s", &R::rnn_gap_bound, F::kValue,
       true},
      {"g_max", "g_max", "N m/s", &R::g_max},
      {"damping", "damping", "", &R::damping},
      {"orientation_error", "orientation_error_rad", "rad",
       &R::orientation_error_rad},
      {"normal_force_error", "normal_force_error_N", "N",
       &R::normal_force_error_N},
      {"link_depth", "link_depths_m", "m", &R::link_depths_m, F::kDeepest},
      {"k_f_hat", "k_f_hat_N_per_m", "N/m", &R::k_f_hat_N_per_m},
      {"k_f_hat_sd", "k_f_hat_sd_N_per_m", "N/m", &R::k_f_hat_sd_N_per_m,
       F::kValue, true},
      {"k_f_true", "k_f_true_N_per_m", "N/m", &R::k_f_true_N_per_m},
      {"k_material", "k_material", "N/m (N/mⁿ for Hunt–Crossley)",
       &R::k_material},
      {"k_f_offset_hat", "k_f_offset_hat_N", "N", &R::k_f_offset_hat_N},
      {"k_f_status", "k_f_status", "", &R::k_f_status},
  };
  return kColumns;
}

std::vector<std::string> CsvFieldNames(const TickColumn& column, int num_dofs) {
  const std::string name(column.csv);
  switch (column.form) {
    case CsvForm::kValue:
    case CsvForm::kDeepest:
      return {name};
    case CsvForm::kPerJoint: {
      std::vector<std::string> names;
      for (int i = 1; i <= num_dofs; ++i)
        names.push_back(name + std::to_string(i));
      return names;
    }
    case CsvForm::kXyz:
      return {name + "x", name + "y", name + "z"};
  }
  return {name};
}

bool IsFinite(const TickRecord& r) {
  for (const TickColumn& c : TickColumns()) {
    if (c.may_be_nan) continue;
    const bool finite = std::visit(
        [&](auto member) {
          const auto& v = r.*member;
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, double>)
            return std::isfinite(v);
          else if constexpr (std::is_base_of_v<Eigen::MatrixBase<V>, V>)
            return v.allFinite();
          else
            return true;  // a count or a status
        },
        c.member);
    if (!finite) return false;
  }
  return true;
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
  std::string header;
  for (const TickColumn& c : TickColumns())
    for (const std::string& name : CsvFieldNames(c, n))
      header += (header.empty() ? "" : ",") + name;
  return header + '\n';
}

// One column's fields of a row, each after a comma.
struct CsvFields {
  std::string* line;
  CsvForm form;
  int n;
  void operator()(double v) const { Put(line, v); }
  void operator()(int v) const { *line += "," + std::to_string(v); }
  void operator()(control::SolveStatus s) const {
    *line += "," + std::string(control::ToString(s));
  }
  void operator()(control::EstimatorStatus s) const {
    *line += "," + std::string(control::ToString(s));
  }
  void operator()(const Eigen::Vector3d& v) const {
    for (int i = 0; i < 3; ++i) Put(line, v[i]);
  }
  void operator()(const Eigen::VectorXd& v) const {
    if (form == CsvForm::kDeepest) {
      Put(line, v.size() ? v.maxCoeff() : 0.0);
      return;
    }
    for (int i = 0; i < n; ++i) Put(line, v[i]);
  }
};

void AppendCsvRow(const TickRecord& r, int n, std::string* chunk) {
  std::string line;
  for (const TickColumn& c : TickColumns())
    std::visit(
        [&](auto member) {
          CsvFields{&line, c.form, n}(r.*member);
        },
        c.member);
  // The first field has no comma before it.
  chunk->append(line, 1, std::string::npos);
  *chunk += '\n';
}

}  // namespace

RunCsvWriter::RunCsvWriter(std::string path, int num_dofs,
                           const LogConfig& options)
    : path_(std::move(path)), num_dofs_(num_dofs), options_(options) {
  if (options.every_ticks < 1)
    throw std::invalid_argument("log.every_ticks must be >= 1");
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

constexpr const char* kLogFormat = "mfstudy run log 4";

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

namespace {

// One column of the log: its values, tick after tick, as doubles (a vector's
// `size` values per tick).
struct LogColumn {
  std::vector<double> values;
  Eigen::Index size{1};
};

LogColumn EncodeColumn(const std::vector<TickRecord>& ticks,
                       const TickColumn& c) {
  LogColumn out;
  std::visit(
      [&](auto member) {
        using V = std::decay_t<decltype(TickRecord{}.*member)>;
        if constexpr (std::is_base_of_v<Eigen::MatrixBase<V>, V>) {
          constexpr Eigen::Index kFixed = V::SizeAtCompileTime;
          out.size = kFixed != Eigen::Dynamic ? kFixed
                     : ticks.empty()          ? 0
                                              : (ticks[0].*member).size();
          for (const TickRecord& r : ticks) {
            const V& v = r.*member;
            if (v.size() != out.size)
              throw std::invalid_argument("run log: " + std::string(c.log) +
                                          " changes size between ticks");
            out.values.insert(out.values.end(), v.data(), v.data() + v.size());
          }
        } else {
          for (const TickRecord& r : ticks)
            out.values.push_back(static_cast<double>(r.*member));
        }
      },
      c.member);
  return out;
}

// A status or count read back: an integer in [0, count).
template <class E>
E FromDouble(double v, int count, std::string_view column) {
  if (!(v >= 0 && v < count && v == std::floor(v)))
    throw std::runtime_error("run log: " + std::string(column) +
                             " is out of range");
  return static_cast<E>(static_cast<int>(v));
}

void DecodeColumn(const json& j, const TickColumn& c,
                  std::vector<TickRecord>* ticks) {
  const size_t n = ticks->size();
  const std::string key(c.log);
  std::visit(
      [&](auto member) {
        using V = std::decay_t<decltype(TickRecord{}.*member)>;
        if constexpr (std::is_base_of_v<Eigen::MatrixBase<V>, V>) {
          const size_t size = j.at(key + "_size").get<size_t>();
          if (V::SizeAtCompileTime != Eigen::Dynamic &&
              size != static_cast<size_t>(V::SizeAtCompileTime))
            throw std::runtime_error("run log: " + key + " has the wrong size");
          const std::vector<double> v = Doubles(j.at(key), size * n);
          for (size_t k = 0; k < n; ++k)
            (*ticks)[k].*member = Eigen::Map<const Eigen::VectorXd>(
                v.data() + size * k, static_cast<Eigen::Index>(size));
        } else {
          const std::vector<double> v = Doubles(j.at(key), n);
          for (size_t k = 0; k < n; ++k) {
            if constexpr (std::is_same_v<V, double>)
              (*ticks)[k].*member = v[k];
            else if constexpr (std::is_same_v<V, int>)
              (*ticks)[k].*member =
                  FromDouble<int>(v[k], std::numeric_limits<int>::max(), key);
            else if constexpr (std::is_same_v<V, control::SolveStatus>)
              (*ticks)[k].*member =
                  FromDouble<V>(v[k], control::kNumSolveStatus, key);
            else
              (*ticks)[k].*member =
                  FromDouble<V>(v[k], control::kNumEstimatorStatus, key);
          }
        }
      },
      c.member);
}

}  // namespace

std::vector<std::uint8_t> EncodeRunLog(const RunLog& log) {
  json j = {{"format", kLogFormat},
            {"num_dofs", log.num_dofs},
            {"ticks", log.ticks.size()}};
  for (const TickColumn& c : TickColumns()) {
    const LogColumn column = EncodeColumn(log.ticks, c);
    if (std::holds_alternative<Eigen::VectorXd TickRecord::*>(c.member) ||
        std::holds_alternative<Eigen::Vector3d TickRecord::*>(c.member))
      j[std::string(c.log) + "_size"] = column.size;
    j[std::string(c.log)] = Bytes(column.values);
  }
  return json::to_msgpack(j);
}

RunLog DecodeRunLog(const std::vector<std::uint8_t>& bytes) {
  try {
    const json j = json::from_msgpack(bytes);
    if (j.value("format", "") != kLogFormat)
      throw std::runtime_error("run log: not an mfstudy run log");
    RunLog log;
    log.num_dofs = j.at("num_dofs").get<int>();
    const size_t n = j.at("ticks").get<size_t>();
    Doubles(j.at("t_s"), n);  // the count checked before it is allocated
    log.ticks.resize(n);
    for (const TickColumn& c : TickColumns()) DecodeColumn(j, c, &log.ticks);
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
