// Synergies from raw EMG in one call (paper §2.1-2.2): each channel through
// the EMG chain (band-pass, rectification, low-pass envelope), normalised to
// its maximum, optionally resampled (the envelope is band-limited to a few Hz,
// so 100 Hz loses nothing and makes NMF ten times cheaper), then NMF with N
// given or chosen by a VAF threshold.
#ifndef MSYN_SYNERGY_EXTRACT_H
#define MSYN_SYNERGY_EXTRACT_H

#include <stddef.h>

#include "export.h"
#include "emg.h"
#include "nmf.h"

MSYN_BEGIN_DECLS

/// Settings of the whole extraction.
typedef struct msyn_extract_def {
    msyn_emg_def emg;    ///< the EMG chain
    msyn_nmf_def nmf;    ///< NMF settings (n_synergies used when n_synergies > 0)
    double rate;         ///< resample envelopes to this rate (Hz), 0 keeps the input rate
    int n_synergies;     ///< N, or 0 to choose N by the VAF threshold
    double vaf;          ///< threshold for choosing N (0.90)
} msyn_extract_def;

/// The paper's chain, NMF defaults, envelopes at 100 Hz, N chosen by VAF 0.90.
msyn_extract_def msyn_default_extract_def(void);

/// raw: m channels x n samples at fs, channel-major (raw[c * n + t]). On success r
/// holds W (m x N) and C (N x n_out) at def->rate; *rate_out gets C's rate.
int msyn_extract_synergies(const double *raw, int m, int n, double fs, const msyn_extract_def *def,
                           msyn_nmf_result *r, double *rate_out, char *err, size_t err_len);

MSYN_END_DECLS

#endif
