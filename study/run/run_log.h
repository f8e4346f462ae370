#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "control/kf_estimator.h"
#include "control/rnn_solver.h"
#include "study/config/config.h"

struct gzFile_s;  // zlib's, whose header stays out of this one

namespace mfstudy::study {

/// Everything logged at one control tick (one CSV row).
struct TickRecord {
  double t_s{};
  /// Joint angles [rad], commanded ω [rad/s], plant speeds [rad/s].
  Eigen::VectorXd q, omega, dq;
  /// Tool point [m], contact force on the tool [N].
  Eigen::Vector3d p_W, f_W;
  double depth_m{};
  /// Normal force magnitude nᵀ f as the force sensor reads it (identify's
  /// `force`).
  double force_N{};
  /// −nᵀ F_d, the desired normal force.
  double force_desired_N{};
  double depth_rate_m_per_s{};
  /// Contact torque Jᵀ F [N m], motor torques [N m].
  Eigen::VectorXd tau, motor;
  /// ‖S_tᵀ Σ̄_f S_t (f(θ) − x_d)‖.
  double position_error_m{};
  /// ‖F − F_d‖.
  double force_error_N{};
  /// |nᵀF − nᵀF_d|, n the normal at the tool.
  double normal_force_error_N{};
  /// ‖Jᵀ F‖.
  double tau_norm_Nm{};
  /// Angle of the tool axis from z_d (0 without the task).
  double orientation_error_rad{};
  control::SolveStatus solver_status{control::SolveStatus::kMaxIterations};
  double kkt_residual{};
  int iterations{};
  /// ‖ω − ω_exact‖∞ against CGAL's exact optimum (NaN where the tick was not
  /// solved exactly).
  double rnn_gap{};
  /// The primal-dual certificate's bound on ‖ω − ω*‖₂ (NaN where the tick was
  /// not certified or the certificate has no bound).
  double rnn_gap_bound{};
  /// max g(ω) of (18) at the command.
  double g_max{};
  /// JMPI's λ² (0 for the RNN).
  double damping{};
  /// The k̂_f the controller used this tick [N/m], the deviation its
  /// estimator claims (NaN without an estimator or a claim), and the
  /// material's true tangent stiffness ∂F_n/∂δ at the tool's depth (the
  /// stiffness itself for the linear and Kelvin–Voigt laws; n k δⁿ⁻¹ for
  /// Hunt–Crossley), 0 out of contact.
  double k_f_hat_N_per_m{};
  double k_f_hat_sd_N_per_m{};
  /// The estimator's offset b̂ [N] of F = k_f d + b (0 without one) and how
  /// it stands (`prior` for a fixed k̂_f).
  double k_f_offset_hat_N{};
  control::EstimatorStatus k_f_status{control::EstimatorStatus::kPrior};
  double k_f_true_N_per_m{};
  /// The material's stiffness parameter at the contact point (N/m, N/mⁿ for
  /// Hunt–Crossley; 0 out of contact): where it changes, the material did.
  double k_material{};
  /// How deep each capsule of RobotModel::link_capsules() (the tool's body
  /// apart) reaches into the surface [m], 0 where it is clear.
  Eigen::VectorXd link_depths_m;
};

struct RunLog {
  int num_dofs{};
  std::vector<TickRecord> ticks;
};

/// A member of TickRecord that a column holds.
using TickMember =
    std::variant<double TickRecord::*, Eigen::VectorXd TickRecord::*,
                 Eigen::Vector3d TickRecord::*, int TickRecord::*,
                 control::SolveStatus TickRecord::*,
                 control::EstimatorStatus TickRecord::*>;

/// How the CSV writes a column's member: one field; one per joint (q1..qn);
/// x, y, z (px, py, pz); the largest of a vector (the deepest link).
enum class CsvForm { kValue, kPerJoint, kXyz, kDeepest };

/// One column of a run's log.
struct TickColumn {
  /// The CSV's header: the name, or the prefix of its per-joint or x, y, z
  /// fields.
  std::string_view csv;
  /// Its key in the binary log (EncodeRunLog).
  std::string_view log;
  /// As docs/outputs.md writes it ("" where it has none).
  std::string_view unit;
  TickMember member;
  CsvForm form{CsvForm::kValue};
  /// NaN where the value does not exist for the tick (an empty CSV field);
  /// every other number of a logged record is finite.
  bool may_be_nan{false};
};

/// Every column of a tick record, in the CSV's order. The CSV writer, the
/// log's encoder and decoder and IsFinite read this table, and
/// docs/outputs.md lists it (tests/study/run/run_log_test.cc compares the
/// two).
const std::vector<TickColumn>& TickColumns();

/// A column's fields in the CSV's header: its name; name1..nameN per joint;
/// namex, namey, namez.
std::vector<std::string> CsvFieldNames(const TickColumn& column, int num_dofs);

/// Whether every value of the record is finite, the columns that may be NaN
/// apart. A run logs only finite records: it stops at the first that is not.
bool IsFinite(const TickRecord& r);

class CsvSink;

/// A run's CSV written tick by tick as the run goes: one header row, then a
/// row per kept tick (the columns: docs/outputs.md); the last tick is always
/// kept. @throws std::runtime_error if a write fails (at Add or Close).
class RunCsvWriter {
 public:
  /// `options`: which ticks the CSV keeps and whether it is gzipped (its
  /// `csv` flag is the caller's).
  RunCsvWriter(std::string path, int num_dofs, const LogConfig& options);
  ~RunCsvWriter();
  void Add(const TickRecord& record);
  /// Starts the file again, empty but for its header.
  void Discard();
  /// Writes what is held and checks the file.
  void Close();

 private:
  void Open();
  std::string path_;
  int num_dofs_;
  LogConfig options_;
  std::unique_ptr<CsvSink> sink_;
  std::string chunk_;
  size_t count_{0};
  /// The last tick, while it is not one of every k-th.
  std::optional<TickRecord> held_;
};

/// A run's whole log written as the run goes, for the report to read back
/// (ReadRunLogFile): gzip (level 1) of chunks of up to kTicksPerChunk ticks,
/// each its size in 8 bytes and an EncodeRunLog. At most one chunk is in
/// memory. @throws std::runtime_error if a write fails.
class RunLogFileWriter {
 public:
  static constexpr size_t kTicksPerChunk = 4096;
  RunLogFileWriter(std::string path, int num_dofs);
  ~RunLogFileWriter();
  RunLogFileWriter(const RunLogFileWriter&) = delete;
  RunLogFileWriter& operator=(const RunLogFileWriter&) = delete;
  void Add(const TickRecord& record);
  /// Starts the file again, empty.
  void Discard();
  void Close();

 private:
  void Open();
  std::string path_;
  gzFile_s* gz_{nullptr};  // zlib's gzFile
  RunLog chunk_;
};

/// The log a RunLogFileWriter wrote. @throws std::runtime_error if the file
/// cannot be read or is not such a log.
RunLog ReadRunLogFile(const std::string& path);

/// The whole log, every value bit for bit, as MessagePack (nlohmann_json):
/// one binary column of native doubles per field, so a run read back from the
/// run cache draws the same figures as the run that made it.
std::vector<std::uint8_t> EncodeRunLog(const RunLog& log);

/// The log EncodeRunLog encoded. @throws std::runtime_error if `bytes` are
/// not such a log (a damaged cache entry).
RunLog DecodeRunLog(const std::vector<std::uint8_t>& bytes);

}  // namespace mfstudy::study
