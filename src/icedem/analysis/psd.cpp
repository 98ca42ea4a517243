#include "icedem/analysis/psd.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>

namespace icedem {

namespace {

// FFTW's planner is not thread-safe (fftw_execute is): plans are made and destroyed under this.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
template <class T>
using FftwBuffer = std::unique_ptr<T[], FftwFree>;

template <class T>
FftwBuffer<T> fftw_buffer(std::size_t n) {
  auto* p = static_cast<T*>(fftw_malloc(n * sizeof(T)));
  if (p == nullptr) throw std::bad_alloc();
  return FftwBuffer<T>(p);
}

// A real-to-complex transform of n samples, `in` -> `out` (n / 2 + 1 bins), with its own buffers.
class RealFft {
 public:
  explicit RealFft(std::size_t n)
      : in_(fftw_buffer<double>(n)), out_(fftw_buffer<fftw_complex>(n / 2 + 1)) {
    std::lock_guard lock(planner_mutex());
    plan_ = fftw_plan_dft_r2c_1d(static_cast<int>(n), in_.get(), out_.get(), FFTW_ESTIMATE);
    if (plan_ == nullptr) throw std::runtime_error("welch_psd: FFTW could not make a plan");
  }
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;
  ~RealFft() {
    std::lock_guard lock(planner_mutex());
    fftw_destroy_plan(plan_);
  }

  double* in() { return in_.get(); }
  const fftw_complex* out() const { return out_.get(); }
  void execute() { fftw_execute(plan_); }

 private:
  FftwBuffer<double> in_;
  FftwBuffer<fftw_complex> out_;
  fftw_plan plan_ = nullptr;
};

void require_finite(const std::vector<double>& x, const char* what) {
  for (double v : x)
    if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + ": non-finite sample");
}

// Removes the least-squares line a + b (i - c), c the mid index, from p[0..n) in place.
void detrend_in_place(double* p, std::size_t n) {
  if (n == 0) return;
  const double c = 0.5 * static_cast<double>(n - 1);
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += p[i];
  mean /= static_cast<double>(n);
  double stt = 0.0, sty = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) - c;
    stt += t * t;
    sty += t * (p[i] - mean);
  }
  const double slope = stt > 0.0 ? sty / stt : 0.0;
  for (std::size_t i = 0; i < n; ++i) p[i] -= mean + slope * (static_cast<double>(i) - c);
}

// Direct form II transposed biquad with a0 = 1.
struct Biquad {
  double b0, b1, b2, a1, a2;

  // Runs over y in place, starting from the steady state for a constant input y[0].
  void run(std::vector<double>& y) const {
    if (y.empty()) return;
    const double gain = (b0 + b1 + b2) / (1.0 + a1 + a2);  // response to a constant
    double z1 = (gain - b0) * y[0];
    double z2 = (b2 - a2 * gain) * y[0];
    for (double& v : y) {
      const double in = v;
      const double out = b0 * in + z1;
      z1 = b1 * in - a1 * out + z2;
      z2 = b2 * in - a2 * out;
      v = out;
    }
  }
};

// 2nd-order Butterworth low-pass by the bilinear transform, pre-warped at the cutoff.
Biquad butterworth_lowpass(double fs, double cutoff) {
  const double k = std::tan(std::numbers::pi * cutoff / fs);
  const double k2 = k * k;
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k2);
  const double b0 = k2 * norm;
  return {b0, 2.0 * b0, b0, 2.0 * (k2 - 1.0) * norm, (1.0 - std::numbers::sqrt2 * k + k2) * norm};
}

}  // namespace

double Spectrum::dominant_frequency(double f_min) const {
  double best_f = std::numeric_limits<double>::quiet_NaN();
  double best_p = -std::numeric_limits<double>::infinity();
  const std::size_t n = std::min(frequency.size(), density.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (frequency[k] <= 0.0 || !(frequency[k] > f_min)) continue;
    if (density[k] > best_p) {
      best_p = density[k];
      best_f = frequency[k];
    }
  }
  return best_f;
}

std::vector<double> detrend_linear(const std::vector<double>& x) {
  std::vector<double> r = x;
  detrend_in_place(r.data(), r.size());
  return r;
}

Spectrum welch_psd(const std::vector<double>& x, double fs, const WelchOptions& options) {
  if (!(fs > 0.0) || !std::isfinite(fs))
    throw std::invalid_argument("welch_psd: the sampling rate must be positive");
  if (x.size() < 8) throw std::invalid_argument("welch_psd: fewer than 8 samples");
  require_finite(x, "welch_psd");
  if (!(options.overlap >= 0.0 && options.overlap < 1.0))
    throw std::invalid_argument("welch_psd: overlap must lie in [0, 1)");
  if (!(options.segment_duration > 0.0))
    throw std::invalid_argument("welch_psd: segment_duration must be positive");

  const std::size_t n = x.size();
  const double samples = options.segment_duration * fs;
  const std::size_t len =
      samples >= static_cast<double>(n) ? n : static_cast<std::size_t>(std::llround(samples));
  if (len < 8) throw std::invalid_argument("welch_psd: a segment of fewer than 8 samples");
  const auto kept =
      static_cast<std::size_t>(std::floor(options.overlap * static_cast<double>(len)));
  const std::size_t hop = std::max<std::size_t>(1, len - std::min(kept, len - 1));
  const std::size_t segments = (n - len) / hop + 1;
  const std::size_t bins = len / 2 + 1;

  // Periodic Hann window (exactly constant overlap-add at 50 %) and its power sum(w^2).
  std::vector<double> window(len);
  double power = 0.0;
  for (std::size_t i = 0; i < len; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                     static_cast<double>(len));
    power += window[i] * window[i];
  }

  RealFft fft(len);
  std::vector<double> sum(bins, 0.0);
  for (std::size_t s = 0; s < segments; ++s) {
    double* in = fft.in();
    std::copy_n(x.begin() + static_cast<std::ptrdiff_t>(s * hop), len, in);
    if (options.detrend) detrend_in_place(in, len);
    for (std::size_t i = 0; i < len; ++i) in[i] *= window[i];
    fft.execute();
    const fftw_complex* out = fft.out();
    for (std::size_t k = 0; k < bins; ++k) sum[k] += out[k][0] * out[k][0] + out[k][1] * out[k][1];
  }

  Spectrum sp;
  sp.segment_duration = static_cast<double>(len) / fs;
  sp.segments = segments;
  sp.frequency.resize(bins);
  sp.density.resize(bins);
  const double scale = 1.0 / (fs * power * static_cast<double>(segments));
  for (std::size_t k = 0; k < bins; ++k) {
    sp.frequency[k] = static_cast<double>(k) * fs / static_cast<double>(len);
    // one-sided: the negative frequencies folded onto the positive ones, except 0 and fs/2
    const bool single = k == 0 || (len % 2 == 0 && k == len / 2);
    sp.density[k] = (single ? 1.0 : 2.0) * scale * sum[k];
  }
  return sp;
}

std::size_t lowpass_settling_samples(double fs, double cutoff) {
  return static_cast<std::size_t>(std::ceil(fs / cutoff));
}

std::vector<double> lowpass_zero_phase(const std::vector<double>& x, double fs, double cutoff) {
  if (!(fs > 0.0) || !std::isfinite(fs))
    throw std::invalid_argument("lowpass_zero_phase: the sampling rate must be positive");
  if (!(cutoff > 0.0 && cutoff < 0.5 * fs))
    throw std::invalid_argument("lowpass_zero_phase: the cutoff must lie in (0, fs/2)");
  require_finite(x, "lowpass_zero_phase");
  const std::size_t n = x.size();
  if (n == 0) return {};

  constexpr std::size_t kOrder = 2;
  // the padding spans the filter's settling time (about fs / cutoff samples), at least 3 x order
  const std::size_t settle = lowpass_settling_samples(fs, cutoff);
  const std::size_t pad = std::min<std::size_t>(std::max<std::size_t>(3 * kOrder, settle), n - 1);
  // Odd reflection about the end samples: 2 x[0] - x[pad..1], x, 2 x[n-1] - x[n-2..n-1-pad].
  std::vector<double> y(n + 2 * pad);
  for (std::size_t i = 0; i < pad; ++i) y[i] = 2.0 * x[0] - x[pad - i];
  std::copy(x.begin(), x.end(), y.begin() + static_cast<std::ptrdiff_t>(pad));
  for (std::size_t i = 0; i < pad; ++i) y[pad + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];

  const Biquad f = butterworth_lowpass(fs, cutoff);
  f.run(y);
  std::reverse(y.begin(), y.end());
  f.run(y);
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<std::ptrdiff_t>(pad),
          y.begin() + static_cast<std::ptrdiff_t>(pad + n)};
}

}  // namespace icedem
