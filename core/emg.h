// EMG processing (paper §2.2): Butterworth design by bilinear transform,
// zero-phase filtering the way scipy.signal.filtfilt does it (odd padding,
// lfilter_zi steady state), rectification, envelope, normalisation,
// resampling and concatenation of trials. Plain arrays, no model state.
#ifndef MSYN_EMG_H
#define MSYN_EMG_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// Largest digital filter order msyn_butter builds (a band-pass of order N has order 2N).
enum { MSYN_IIR_MAX_ORDER = 16 };

/// Butterworth response types.
enum { MSYN_BUTTER_LOWPASS = 0, MSYN_BUTTER_HIGHPASS = 1, MSYN_BUTTER_BANDPASS = 2 };

/// A digital IIR filter in transfer-function form b(z)/a(z), a[0] = 1, order+1 taps each.
typedef struct msyn_iir {
    int order;
    double b[MSYN_IIR_MAX_ORDER + 1], a[MSYN_IIR_MAX_ORDER + 1];
} msyn_iir;

/// scipy.signal.butter(order, f1 or [f1, f2], type, fs=fs) in 'ba' form; 0 or MSYN_EINVAL.
int msyn_butter(int order, int type, double f1, double f2, double fs, msyn_iir *f, char *err,
                size_t err_len);
/// Steady-state initial conditions of the step response (scipy lfilter_zi), zi[0..order).
int msyn_lfilter_zi(const msyn_iir *f, double *zi);
/// Direct form II transposed filtering of x[0..n) into y (may alias x); z[0..order) is the state.
void msyn_lfilter(const msyn_iir *f, const double *x, int n, double *y, double *z);
/// Zero-phase forward-backward filtering (scipy filtfilt, odd padding of 3*(order+1)); y may alias x.
int msyn_filtfilt(const msyn_iir *f, const double *x, int n, double *y, char *err, size_t err_len);
/// The padding filtfilt uses for this filter: 3 * max(len(a), len(b)); n must exceed it.
int msyn_filtfilt_padlen(const msyn_iir *f);

/// EMG chain settings: band-pass, rectification, low-pass envelope.
typedef struct msyn_emg_def {
    double band_low_hz, band_high_hz; ///< band-pass edges (10, 450)
    int band_order;                   ///< Butterworth order of the band-pass prototype (4)
    double envelope_hz;               ///< low-pass cut-off of the envelope (6)
    int envelope_order;               ///< Butterworth order of the low-pass (4)
} msyn_emg_def;

/// The paper's chain: 4th-order 10-450 Hz band-pass, rectification, 4th-order 6 Hz low-pass.
msyn_emg_def msyn_default_emg_def(void);
/// Raw channel x[0..n) sampled at fs (>= 1 kHz) to its envelope env (may alias x), clipped at 0.
int msyn_emg_envelope(const msyn_emg_def *d, const double *x, int n, double fs, double *env,
                      char *err, size_t err_len);
/// Full-wave rectification in place.
void msyn_rectify(double *x, int n);
/// Divide x by mvc, or by max(x) when mvc <= 0; *scale gets the divisor. MSYN_EINVAL if it is not > 0.
int msyn_emg_normalise(double *x, int n, double mvc, double *scale);
/// Samples at rate fs_out covering a record of n samples at fs_in (first sample kept);
/// 0 for bad arguments or a count beyond an int.
int msyn_emg_resample_count(int n, double fs_in, double fs_out);
/// Linear interpolation of x (n at fs_in) onto msyn_emg_resample_count(...) samples at fs_out.
int msyn_emg_resample(const double *x, int n, double fs_in, double fs_out, double *y);
/// Concatenate trials (each m x n_t, row-major, channels as rows) into out (m x sum n_t).
void msyn_emg_concat(const double *const *trials, const int *n_t, int n_trials, int m, double *out);

MSYN_END_DECLS

#endif
