// Synergies from EMG in one call (paper §2.1-2.2): each channel of each trial
// through the EMG chain (band-pass, rectification, low-pass envelope) or taken
// as an envelope already, optionally resampled (the envelope is band-limited
// to a few Hz, so 100 Hz loses nothing and makes NMF ten times cheaper), the
// trials concatenated, each channel normalised to its maximum (or an MVC
// value), then NMF with N given or chosen by a VAF threshold; optionally only
// some rows kept, with the fit of those rows alone. msyn_extract_synergies is
// the one-record case the pipeline uses; msyn_extract_trials is `msyn extract`.
#ifndef MSYN_SYNERGY_EXTRACT_H
#define MSYN_SYNERGY_EXTRACT_H

#include <stddef.h>

#include "export.h"
#include "emg.h"
#include "nmf.h"
#include "synergy_set.h"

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

/// One trial: m channels x n samples at fs, channel-major (data[c * n + t]).
typedef struct msyn_emg_trial {
    const double *data;
    int n;
    double fs;           ///< Hz
} msyn_emg_trial;

/// Settings of an extraction from trials: msyn_extract_def's and these.
typedef struct msyn_trials_def {
    msyn_extract_def extract;   ///< rate 0: the trials' own (common) rate
    int envelope;               ///< 1: the data are envelopes already (>= 0): no EMG chain
    int normalise;              ///< 1: each channel divided by mvc[c], or its maximum over all trials
    const double *mvc;          ///< m divisors (> 0), or NULL
    const char *const *keep;    ///< n_keep channel names to keep in `kept`, or NULL
    const char *const *keep_as; ///< their names there, or NULL (the channels')
    int n_keep;
} msyn_trials_def;

/// msyn_default_extract_def at the input rate, raw EMG, normalised to the maximum, every row kept.
msyn_trials_def msyn_default_trials_def(void);

/// What msyn_extract_trials found (owned: msyn_trials_result_free).
typedef struct msyn_trials_result {
    msyn_synergy_set all;   ///< W (m x N) named by channel; C (N x n_samples) at rate, the
                            ///< trials following each other one sample apart from t = 0
    msyn_synergy_set kept;  ///< the kept rows of W (renamed), C as in all (empty without keep)
    msyn_nmf_result nmf;    ///< the factorisation (its W and C are all's)
    double *scale;          ///< m normalisation divisors (1 without normalisation)
    double *vaf_by_n;       ///< VAF of N = 1.. (m entries, NAN past the N tried; N chosen by VAF)
    int reached;            ///< the VAF threshold was reached (N chosen by VAF)
    double vaf_kept, r2_kept; ///< of the kept rows alone (with keep)
    double rate;            ///< Hz of C
    int n_samples;
    double nmf_seconds;     ///< spent factorising
    int failed_trial, failed_channel; ///< on a data error (envelope, normalisation): where, else -1
} msyn_trials_result;

/// trials: n_trials records of the same m channels, named channels[0..m)
/// (NULL: no names, r->all and r->kept stay empty, only r->nmf is set). 0 or
/// a negative code with a message (MSYN_EINVAL: bad settings or data, see
/// failed_trial and failed_channel).
int msyn_extract_trials(const msyn_emg_trial *trials, int n_trials, int m,
                        const char *const *channels, const msyn_trials_def *def,
                        msyn_trials_result *r, char *err, size_t err_len);
/// Free a result's arrays and zero it.
void msyn_trials_result_free(msyn_trials_result *r);

MSYN_END_DECLS

#endif
