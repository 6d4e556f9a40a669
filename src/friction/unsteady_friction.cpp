// Unsteady friction terms.
#include "friction/unsteady_friction.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "surge/friction.hpp"
#include "util/vector_clones.hpp"

namespace surge {

ConvolutionFriction::ConvolutionFriction(const ExponentialSum& weighting, ConvolutionUpdate form,
                                         double dimensionlessStep, int points, double lossPerFlow)
    : UnsteadyFriction(points),
      name_(weighting.name),
      form_(form),
      terms_(static_cast<int>(weighting.weights.size())),
      points_(points),
      lossPerFlow_(lossPerFlow),
      state_(static_cast<std::size_t>(terms_) * points, 0.0) {
  for (int k = 0; k < terms_; ++k) {
    const double m = weighting.weights[k], nDt = weighting.exponents[k] * dimensionlessStep;
    const double decay = std::exp(-nDt);
    decay_.push_back(decay);
    switch (form) {
      case ConvolutionUpdate::trikha: gain_.push_back(m); break;                           // the seed's eq. (5)
      case ConvolutionUpdate::vitkovsky: gain_.push_back(m * std::exp(-0.5 * nDt)); break;  // midpoint
      case ConvolutionUpdate::exact_linear:
        // Exact for U linear over the step: ∫_0^Δτ e^(−n s) ds / Δτ, with its small-nΔτ limit.
        gain_.push_back(m * (nDt > 1e-8 ? -std::expm1(-nDt) / nDt : 1.0 - 0.5 * nDt));
        break;
    }
  }
}

namespace {

// Eight points in one value of GCC/Clang's vector extension (one AVX-512 register, two AVX2 or four
// SSE ones in the other clones).
typedef double PointBlock __attribute__((vector_size(64)));
constexpr int kBlock = 8;

// y_k ← a_k y_k + b_k ΔQ and loss = scale · Σ_k y_k. Blocks of eight points run through all terms with
// ΔQ and the running sum in registers, so each term-point costs one load and one store of y_k (a
// term-by-term sweep over all points also reloads and stores the sum). Every point still adds its
// terms in the order k = 0, 1, …, as the scalar tail does: results are the same in any instruction
// set (util/vector_clones.hpp).
SURGE_HOT_LOOP void convolutionUpdate(int terms, int points, const double* __restrict decay,
                                      const double* __restrict gain, const double* __restrict flowNew,
                                      const double* __restrict flowOld, double* __restrict state,
                                      double* __restrict loss, double scale) {
  const std::size_t stride = static_cast<std::size_t>(points);
  int j = 0;
  for (; j + kBlock <= points; j += kBlock) {
    // memcpy: the unaligned vector loads and stores (no alignment is assumed for the arrays).
    PointBlock newer, older, sum = {};
    std::memcpy(&newer, flowNew + j, sizeof newer);
    std::memcpy(&older, flowOld + j, sizeof older);
    const PointBlock change = newer - older;
    for (int k = 0; k < terms; ++k) {
      double* y = state + k * stride + j;
      PointBlock history;
      std::memcpy(&history, y, sizeof history);
      history = decay[k] * history + gain[k] * change;
      std::memcpy(y, &history, sizeof history);
      sum += history;
    }
    sum *= scale;
    std::memcpy(loss + j, &sum, sizeof sum);
  }
  for (; j < points; ++j) {
    const double change = flowNew[j] - flowOld[j];
    double sum = 0.0;
    for (int k = 0; k < terms; ++k) {
      double& y = state[k * stride + j];
      y = decay[k] * y + gain[k] * change;
      sum += y;
    }
    loss[j] = sum * scale;
  }
}

}  // namespace

void ConvolutionFriction::update(const double* flowNew, const double* flowOld) {
  convolutionUpdate(terms_, points_, decay_.data(), gain_.data(), flowNew, flowOld, state_.data(), headLoss_.data(),
                    lossPerFlow_);
}

std::string ConvolutionFriction::describe() const {
  std::ostringstream out;
  out << "convolution, " << terms_ << " terms (" << name_ << "), update " << convolutionUpdateName(form_);
  return out.str();
}

InstantaneousAccelerationFriction::InstantaneousAccelerationFriction(double coefficient, double waveSpeed, double dx,
                                                                     double dt, double area, double gravity, int points)
    : UnsteadyFriction(points),
      coefficient_(coefficient),
      waveSpeed_(waveSpeed),
      dx_(dx),
      dt_(dt),
      area_(area),
      gravity_(gravity),
      points_(points) {}

void InstantaneousAccelerationFriction::update(const double* flowNew, const double* flowOld) {
  const double scale = coefficient_ * dx_ / (gravity_ * area_);  // k Δx / (g A): flows to velocities
  const double perStep = 1.0 / dt_, convective = waveSpeed_ / dx_;
  double* loss = headLoss_.data();
  auto at = [&](int j, double gradientTimesDx) {
    const double sign = (flowNew[j] > 0.0) - (flowNew[j] < 0.0);
    loss[j] = scale * ((flowNew[j] - flowOld[j]) * perStep + convective * sign * std::abs(gradientTimesDx));
  };
  // Central differences inside, one-sided at the two ends (no index branch in the loop).
  at(0, flowNew[1] - flowNew[0]);
  for (int j = 1; j + 1 < points_; ++j) at(j, 0.5 * (flowNew[j + 1] - flowNew[j - 1]));
  at(points_ - 1, flowNew[points_ - 1] - flowNew[points_ - 2]);
}

std::string InstantaneousAccelerationFriction::describe() const {
  std::ostringstream out;
  out << "instantaneous acceleration (Brunone, Vitkovsky sign), k = " << coefficient_;
  return out.str();
}

double vardyShearDecayCoefficient(double reynolds) {
  if (reynolds < kLaminarReynoldsLimit) return 0.00476;
  return 7.41 / std::pow(reynolds, std::log10(14.3 / std::pow(reynolds, 0.05)));
}

double brunoneCoefficient(double reynolds) { return std::sqrt(vardyShearDecayCoefficient(reynolds)) / 2.0; }

}  // namespace surge
