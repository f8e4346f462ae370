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

}  // namespace mfstudy::study
