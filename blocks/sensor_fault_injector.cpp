#include "blocks/sensor_fault_injector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "blocks/framework/context.h"
#include "solvers/counter_based_normal.h"
#include "solvers/message_number.h"

namespace idlearn {
namespace {

constexpr std::uint64_t kNaNStream = 0;
constexpr std::uint64_t kSpikeStream = 1;
constexpr std::uint64_t kDropoutStream = 2;

void CheckProbability(const char* name, double value) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(std::string("SensorFaultInjector: ") + name + " must be in [0, 1], got " +
                                MessageNumber(value));
  }
}

}  // namespace

SensorFaultInjector::SensorFaultInjector(int size, const Params& params, double period_sec)
    : size_(size), params_(params) {
  if (size < 1) throw std::invalid_argument("SensorFaultInjector: size must be >= 1, got " + std::to_string(size));
  if (!(period_sec > 0.0) || !std::isfinite(period_sec)) {
    throw std::invalid_argument("SensorFaultInjector: period_sec must be finite and > 0, got " +
                                MessageNumber(period_sec));
  }
  CheckProbability("nan_probability", params.nan_probability);
  CheckProbability("spike_probability", params.spike_probability);
  CheckProbability("dropout_probability", params.dropout_probability);
  if (!std::isfinite(params.spike_size)) {
    throw std::invalid_argument("SensorFaultInjector: spike_size must be finite, got " +
                                MessageNumber(params.spike_size));
  }
  if (params.dropout_ticks < 1 || params.dropout_ticks > kMaxDropoutTicks) {
    throw std::invalid_argument("SensorFaultInjector: dropout_ticks must be in [1, " +
                                std::to_string(kMaxDropoutTicks) + "], got " + std::to_string(params.dropout_ticks));
  }
  for (std::size_t f = 0; f < params.scheduled.size(); ++f) {
    const ScheduledFault& fault = params.scheduled[f];
    const std::string where = "SensorFaultInjector: scheduled fault " + std::to_string(f) + ": ";
    if (fault.first_tick < 0) {
      throw std::invalid_argument(where + "first_tick must be >= 0, got " + std::to_string(fault.first_tick));
    }
    if (fault.num_ticks < 1) {
      throw std::invalid_argument(where + "num_ticks must be >= 1, got " + std::to_string(fault.num_ticks));
    }
    if (fault.joint < -1 || fault.joint >= size) {
      throw std::invalid_argument(where + "joint must be -1 (all) or in [0, " + std::to_string(size - 1) + "], got " +
                                  std::to_string(fault.joint));
    }
    if (!std::isfinite(fault.spike)) {
      throw std::invalid_argument(where + "spike must be finite, got " + MessageNumber(fault.spike));
    }
  }
  signal_ = DeclareInputPort("signal", size);
  DeclareOutputPort("corrupted", size, &SensorFaultInjector::CalcCorrupted);
  held_ = DeclareDiscreteState("held", Eigen::VectorXd::Zero(size));
  DeclarePeriodicUpdate(period_sec, &SensorFaultInjector::Update);
}

double SensorFaultInjector::Uniform(std::uint64_t seed, std::int64_t tick, std::uint64_t stream) {
  const std::uint64_t key =
      MixBits(MixBits(seed ^ MixBits(static_cast<std::uint64_t>(tick))) ^ (stream * 0xD1B54A32D192ED03ULL));
  return static_cast<double>(MixBits(key) >> 11) * 0x1.0p-53;
}

bool SensorFaultInjector::InRandomDropout(std::uint64_t seed, std::int64_t tick) const {
  const std::int64_t first = std::max<std::int64_t>(0, tick - params_.dropout_ticks + 1);
  for (std::int64_t start = first; start <= tick; ++start) {
    if (Uniform(seed, start, kDropoutStream) < params_.dropout_probability) return true;
  }
  return false;
}

void SensorFaultInjector::Corrupt(const BlockContext& context, double* out, double* next_held) const {
  const auto u = context.input(signal_);
  const auto held = context.discrete_state(held_);
  const std::uint64_t seed = context.random_seed();
  const std::int64_t tick = context.tick();
  const bool random_nan = params_.nan_probability > 0.0 && Uniform(seed, tick, kNaNStream) < params_.nan_probability;
  const bool random_spike =
      params_.spike_probability > 0.0 && Uniform(seed, tick, kSpikeStream) < params_.spike_probability;
  const bool random_dropout = params_.dropout_probability > 0.0 && InRandomDropout(seed, tick);
  for (int i = 0; i < size_; ++i) {
    bool nan = random_nan || (random_dropout && !params_.dropout_holds);
    bool infinite = false;
    bool hold = random_dropout && params_.dropout_holds;
    double spike = random_spike ? params_.spike_size : 0.0;
    for (const ScheduledFault& fault : params_.scheduled) {
      if (tick < fault.first_tick || tick - fault.first_tick >= fault.num_ticks) continue;
      if (fault.joint >= 0 && fault.joint != i) continue;
      switch (fault.kind) {
        case FaultKind::kNaN:
          nan = true;
          break;
        case FaultKind::kInfinity:
          infinite = true;
          break;
        case FaultKind::kSpike:
          spike += fault.spike;
          break;
        case FaultKind::kHold:
          hold = true;
          break;
      }
    }
    const double base = hold ? held[i] : u[i];
    double value = base + spike;
    if (infinite) value = std::numeric_limits<double>::infinity();
    if (nan) value = std::numeric_limits<double>::quiet_NaN();
    if (out != nullptr) out[i] = value;
    if (next_held != nullptr) next_held[i] = base;
  }
}

void SensorFaultInjector::CalcCorrupted(const BlockContext& context, VectorView out) const {
  Corrupt(context, out.data(), nullptr);
}

void SensorFaultInjector::Update(const BlockContext& context, DiscreteValues& next) const {
  Corrupt(context, nullptr, next.get(held_).data());
}

}  // namespace idlearn
