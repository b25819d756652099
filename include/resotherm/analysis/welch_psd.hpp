#pragma once
// One-sided power spectral density of a rate record by Welch's method
// (P. D. Welch, "The use of fast Fourier transform for the estimation of
// power spectra", IEEE Trans. Audio Electroacoust. 15(2), 1967): segments
// of L samples overlapping by half, each with its mean removed and a Hann
// window w, |FFT|² averaged (FFTW) and scaled so that the PSD integrates to
// the variance: S(f_k) = c·|Σ w_i y_i e^(−2πik i/L)|² / (f_s·Σ w_i²), c = 2
// except at f = 0 and f_s/2 (c = 1); f_k = k·f_s/L. Unit: the rate's unit²/Hz.
//
// White rate noise of density N (the Allan deviation's N/√τ line, u·√s =
// u/√Hz, a two-sided PSD N²) has the one-sided level S = 2N²: its density,
// as the Allan fit gives it, is √(S/2) (white_density()).
#include <cstddef>
#include <span>
#include <vector>

namespace resotherm::analysis {

struct WelchOptions {
  std::size_t segment = 0;  // L; 0: the largest power of two ≤ N/8 (≥ 16 segments half-overlapped), at least 16
};

struct PowerSpectrum {
  std::vector<double> frequency_hz;  // k·f_s/L, k = 0..L/2
  std::vector<double> psd;           // one-sided, unit²/Hz
  std::size_t segment = 0;           // L
  std::size_t segments = 0;          // averaged
  double resolution_hz = 0;          // f_s/L
};

// Throws DataError for a rate ≤ 0 or a segment longer than the record,
// RequestError for a segment < 4. Not to be run while another thread plans an FFTW
// transform (FFTW's planner is not thread-safe).
PowerSpectrum welch_psd(std::span<const double> y, double rate_hz, const WelchOptions& options = {});

// √(mean S / 2) over the bins with lo_hz ≤ f ≤ hi_hz: the white-noise
// density N (u/√Hz) of a flat stretch of the spectrum. NaN without a bin.
double white_density(const PowerSpectrum& s, double lo_hz, double hi_hz);

}  // namespace resotherm::analysis
