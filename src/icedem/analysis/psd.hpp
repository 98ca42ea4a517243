// Signal processing for ice-load records (physics-notes section 7): Welch power spectral density of
// the detrended force (Hann windows, 50 % overlap), its dominant frequency, linear detrending and a
// zero-phase low-pass filter.
#pragma once

#include <cstddef>
#include <vector>

namespace icedem {

struct Spectrum {
  std::vector<double> frequency;  // [Hz], 0 .. fs/2, spacing fs / segment
  std::vector<double> density;    // one-sided power spectral density [unit^2/Hz]
  double segment_duration = 0.0;  // [s]
  std::size_t segments = 0;       // number of averaged segments

  // Frequency of the largest density among the bins strictly above f_min, 0 Hz always excluded
  // [Hz]; the lowest such bin wins a tie. NaN when no bin lies above f_min.
  [[nodiscard]] double dominant_frequency(double f_min = 0.0) const;
};

struct WelchOptions {
  double segment_duration = 10.0;  // [s]; shortened to the record length when longer
  double overlap = 0.5;            // fraction of a segment
  bool detrend = true;             // remove each segment's least-squares straight line
};

// Welch's method on samples x taken at a constant rate fs [Hz]: segments of
// L = round(segment_duration fs) samples (at most the record length) starting every
// L - floor(overlap L) samples, each (optionally detrended and) multiplied by the periodic Hann
// window w, transformed by FFTW (r2c); the periodograms |X_k|^2 / (fs sum(w^2)) are averaged and
// doubled except at 0 Hz and at fs/2, so that sum(density) fs / L equals the mean over the
// segments of sum(w^2 x^2) / sum(w^2): the mean square of the (detrended) signal (Parseval; Hann
// window power normalisation sum(w^2)). Throws std::invalid_argument for fs <= 0, fewer than 8
// samples, non-finite samples, overlap outside [0, 1), or a segment_duration that is not positive
// or gives fewer than 8 samples. Safe to call from several threads at once.
Spectrum welch_psd(const std::vector<double>& x, double fs, const WelchOptions& options = {});

// Least-squares straight line removed (returns the residual).
std::vector<double> detrend_linear(const std::vector<double>& x);

// Zero-phase low-pass: a 2nd-order Butterworth biquad (bilinear transform with pre-warping, so
// |H|^2 = 1/2 at the cutoff) run forwards then backwards (filtfilt; amplitude gain |H|^2, no phase
// shift). The ends are padded by odd reflection over the filter's settling time (fs / cutoff
// samples, at least 3 x filter order, at most what the record allows) and each pass starts from
// the filter's steady state for its first sample (as scipy's filtfilt does): a constant passes
// unchanged. The odd reflection pins the filtered ends to the end samples, and the output rings
// after a jump there: callers that look for extremes leave out about 2 / cutoff at an end without
// samples beyond it (load_analysis.cpp). cutoff in (0, fs/2).
// Throws std::invalid_argument for fs <= 0, a cutoff outside (0, fs/2) or non-finite samples.
std::vector<double> lowpass_zero_phase(const std::vector<double>& x, double fs, double cutoff);

// The low-pass's settling time in samples, ceil(fs / cutoff): its padding's length, and the unit
// of the stretch an analysis leaves out at an end without samples beyond it.
std::size_t lowpass_settling_samples(double fs, double cutoff);

}  // namespace icedem
