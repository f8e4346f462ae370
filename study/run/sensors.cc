#include "study/run/sensors.h"

#include <cmath>

namespace mfstudy::study {
namespace {

// One sensor channel: quantise(true + bias + N(0, σ²)).
double Measure(double truth, double noise, double bias, double quantum,
               std::mt19937_64* rng) {
  double v = truth + bias;
  if (noise > 0) v += std::normal_distribution<double>(0.0, noise)(*rng);
  return quantum > 0 ? quantum * std::round(v / quantum) : v;
}

}  // namespace

SensedState Sense(const model::PlantSample& s, const SensorConfig& c,
                  std::mt19937_64* rng) {
  SensedState out;
  out.q = s.q;
  for (Eigen::Index i = 0; i < s.q.size(); ++i)
    out.q[i] = Measure(s.q[i], c.encoder_noise_rad, c.encoder_bias_rad,
                       c.encoder_quantization_rad, rng);
  for (int i = 0; i < 3; ++i)
    out.f_W[i] = Measure(s.f_W[i], c.force_noise_N, c.force_bias_N,
                         c.force_quantization_N, rng);
  out.exact = out.q == s.q && out.f_W == s.f_W;
  return out;
}

ForceFilter::ForceFilter(double cutoff_hz, double tick_s)
    : gain_(cutoff_hz > 0 ? -std::expm1(-2.0 * M_PI * cutoff_hz * tick_s)
                          : 1.0) {}

Eigen::Vector3d ForceFilter::Filter(const Eigen::Vector3d& f_W) {
  if (!started_) {
    started_ = true;
    y_ = f_W;
  } else {
    y_ += gain_ * (f_W - y_);
  }
  return y_;
}

SensorFrontEnd::SensorFrontEnd(const SensorConfig& sensors, int delay_ticks,
                               double tick_s)
    : filter_(sensors.force_cutoff_hz, tick_s),
      delay_ticks_(delay_ticks),
      pass_through_(sensors.force_cutoff_hz == 0 && delay_ticks == 0) {}

const model::PlantSample& SensorFrontEnd::Read(
    const model::PlantSample& truth) {
  if (pass_through_) return truth;
  samples_.push_back(truth);
  samples_.back().f_W = filter_.Filter(truth.f_W);
  if (static_cast<int>(samples_.size()) > delay_ticks_ + 1)
    samples_.pop_front();
  return samples_.front();
}

}  // namespace mfstudy::study
