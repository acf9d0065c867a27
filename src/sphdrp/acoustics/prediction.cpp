#include "sphdrp/acoustics/prediction.hpp"

#include <fftw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <stdexcept>
#include <type_traits>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"

namespace sphdrp::acoustics {
namespace {

// RAII over FFTW's plan and aligned buffers; no FFTW type leaves this file.
struct PlanDeleter {
  void operator()(fftw_plan p) const { fftw_destroy_plan(p); }
};
using Plan = std::unique_ptr<std::remove_pointer_t<fftw_plan>, PlanDeleter>;
struct FreeDeleter {
  void operator()(void* p) const { fftw_free(p); }
};
template <class T>
using Buffer = std::unique_ptr<T[], FreeDeleter>;

/// A real signal's spectrum: r2c of length n (n/2 + 1 bins) and back.
class RealFft {
 public:
  explicit RealFft(std::size_t n)
      : n_(n),
        real_(static_cast<double*>(fftw_malloc(sizeof(double) * n))),
        spec_(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * (n / 2 + 1)))) {
    if (!real_ || !spec_) throw std::bad_alloc();
    const int ni = static_cast<int>(n);
    forward_.reset(fftw_plan_dft_r2c_1d(ni, real_.get(), spec_.get(), FFTW_ESTIMATE));
    backward_.reset(fftw_plan_dft_c2r_1d(ni, spec_.get(), real_.get(), FFTW_ESTIMATE));
    if (!forward_ || !backward_) throw computation_error("FFTW: planning failed");
  }
  std::size_t bins() const { return n_ / 2 + 1; }
  /// Zero-padded forward transform of x.
  std::vector<std::complex<double>> forward(std::span<const double> x) {
    std::fill(real_.get(), real_.get() + n_, 0.0);
    std::copy(x.begin(), x.end(), real_.get());
    fftw_execute(forward_.get());
    std::vector<std::complex<double>> out(bins());
    for (std::size_t k = 0; k < bins(); ++k) out[k] = {spec_[k][0], spec_[k][1]};
    return out;
  }
  /// Inverse transform (normalised), first m samples.
  std::vector<double> backward(const std::vector<std::complex<double>>& s, std::size_t m) {
    for (std::size_t k = 0; k < bins(); ++k) {
      spec_[k][0] = s[k].real();
      spec_[k][1] = s[k].imag();
    }
    fftw_execute(backward_.get());
    std::vector<double> out(m);
    for (std::size_t i = 0; i < m; ++i) out[i] = real_[i] / static_cast<double>(n_);
    return out;
  }

 private:
  std::size_t n_;
  Buffer<double> real_;
  Buffer<fftw_complex> spec_;
  Plan forward_, backward_;
};

/// Smallest length >= n of the form 2^a 3^b 5^c (fast for FFTW).
std::size_t fft_size(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 2);; ++m) {
    std::size_t r = m;
    for (std::size_t f : {2, 3, 5})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

}  // namespace

DiscreteDispersion::DiscreteDispersion(const GradientOperator& op, Integrator integrator, double dx, double dt,
                                       double c0)
    : mw_(op, Vec3{1.0, 0.0, 0.0}, SymbolForm::directional),
      integrator_(integrator),
      dx_(dx),
      dt_(dt),
      c0_(c0),
      cfl_(c0 * dt / dx) {
  // First maximum of kbar(k dx) on (0, pi]: the top of the propagating branch.
  const int n = 4000;
  double prev = 0.0;
  x_peak_ = pi;
  for (int i = 1; i <= n; ++i) {
    const double x = pi * i / n;
    const double kb = mw_(x);
    if (kb < prev) {
      x_peak_ = pi * (i - 1) / n;
      break;
    }
    prev = kb;
  }
  // Refine with the derivative (bisection on dkbar = 0 around the sample).
  double lo = std::max(0.0, x_peak_ - pi / n), hi = std::min(pi, x_peak_ + pi / n);
  if (mw_.at(lo).dkbar > 0.0 && mw_.at(hi).dkbar < 0.0) {
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (mw_.at(mid).dkbar > 0.0 ? lo : hi) = mid;
    }
    x_peak_ = 0.5 * (lo + hi);
  }
  kbar_peak_ = mw_(x_peak_);
  const double nu_peak = std::min(cfl_ * kbar_peak_, stability_limit_nu(integrator_));
  omega_max_ = discrete_phase(integrator_, nu_peak) / dt_;
}

DiscreteMode DiscreteDispersion::at(double omega) const {
  DiscreteMode m;
  if (!(omega >= 0.0) || !std::isfinite(omega)) throw invalid_input("omega", "must be finite and >= 0");
  if (omega == 0.0) {
    m.propagating = true;
    m.phase_speed = c0_ * mw_.small_k_slope();
    return m;
  }
  if (omega >= omega_max_) return m;
  const double target = omega * dt_;
  // nu with discrete_phase(nu) = omega dt (the phase increases on the branch).
  double lo = 0.0, hi = std::min(cfl_ * kbar_peak_, stability_limit_nu(integrator_));
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (discrete_phase(integrator_, mid) < target ? lo : hi) = mid;
  }
  const double nu = 0.5 * (lo + hi);
  const double kb = nu / cfl_;
  // k dx with kbar(k dx) = kb on (0, x_peak).
  double a = 0.0, b = x_peak_;
  for (int it = 0; it < 200 && b - a > 1e-15 * b; ++it) {
    const double mid = 0.5 * (a + b);
    (mw_(mid) < kb ? a : b) = mid;
  }
  const double x = 0.5 * (a + b);
  m.propagating = true;
  m.k = x / dx_;
  m.phase_speed = omega / m.k;
  const double lambda = std::abs(amplification(integrator_, nu));
  if (lambda < 1.0) {
    const double gamma = -std::log(lambda) / dt_;
    const double cg = c0_ * mw_.at(x).dkbar * discrete_phase_derivative(integrator_, nu);
    if (cg > 0.0) m.attenuation = gamma / cg;
  }
  return m;
}

std::vector<double> predict_signal(std::span<const double> exact, double dt, double distance, double c0,
                                   const DiscreteDispersion& dispersion) {
  if (exact.empty()) return {};
  const std::size_t n = fft_size(2 * exact.size());
  RealFft fft(n);
  auto s = fft.forward(exact);
  for (std::size_t k = 1; k < s.size(); ++k) {
    const double omega = 2.0 * pi * static_cast<double>(k) / (static_cast<double>(n) * dt);
    const DiscreteMode m = dispersion.at(omega);
    if (!m.propagating) {
      s[k] = 0.0;
      continue;
    }
    const double phase = (m.k - omega / c0) * distance;
    s[k] *= std::exp(std::complex<double>(-m.attenuation * distance, -phase));
  }
  if (n % 2 == 0) s.back() = std::complex<double>(s.back().real(), 0.0);
  return fft.backward(s, exact.size());
}

std::vector<DispersionSample> measure_phase_speed(std::span<const double> p1, std::span<const double> p2, double dt,
                                                  double distance, double c0, const DiscreteDispersion& dispersion,
                                                  double min_weight) {
  if (p1.size() != p2.size() || p1.empty()) throw invalid_input("probes", "the two records differ in length");
  if (!(distance > 0.0)) throw invalid_input("probe", "the second probe must lie downstream of the first");
  const std::size_t n = fft_size(4 * p1.size());
  RealFft fft(n);
  const auto s1 = fft.forward(p1);
  const auto s2 = fft.forward(p2);
  double smax = 0.0;
  for (const auto& z : s1) smax = std::max(smax, std::abs(z));
  std::size_t last = 0;  // the last bin of weight >= min_weight
  for (std::size_t k = 1; k < s1.size(); ++k)
    if (std::abs(s1[k]) / smax >= min_weight) last = k;
  std::vector<DispersionSample> out;
  double reference = 0.0;  // the unwrapped residual at the last reliable frequency (r(0) = 0)
  bool slipped = false;
  for (std::size_t k = 1; k <= last; ++k) {
    const double omega = 2.0 * pi * static_cast<double>(k) / (static_cast<double>(n) * dt);
    const double w = std::abs(s1[k]) / smax;
    const double raw = std::arg(s1[k] * std::conj(s2[k]) * std::polar(1.0, -omega * distance / c0));
    const double r = raw + 2.0 * pi * std::round((reference - raw) / (2.0 * pi));
    const bool reliable = w >= min_weight;
    if (reliable) {
      if (std::abs(r - reference) > 0.5 * pi) slipped = true;
      reference = r;
    }
    DispersionSample ds;
    ds.omega = omega;
    ds.weight = w;
    ds.phase = omega * distance / c0 + r;
    ds.ambiguous = !reliable || slipped;
    ds.c_measured = ds.phase > 0.0 ? omega * distance / ds.phase / c0 : 0.0;
    const DiscreteMode m = dispersion.at(omega);
    ds.kdx_theory = m.propagating ? m.k * dispersion.dx() : 0.0;
    ds.c_theory = m.propagating ? m.phase_speed / c0 : 0.0;
    out.push_back(ds);
  }
  return out;
}

}  // namespace sphdrp::acoustics
