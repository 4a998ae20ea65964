// The pipeline's first half (paper §2.1-2.2): from the raw EMG of many
// recorded throws to the synergies W and the coefficients C_init(t) the
// skeleton replays — synergies extracted from every channel
// (msyn_extract_synergies), the throws found in the synergy activity and
// averaged on a normalised time base (msyn_segment_throws,
// msyn_average_segments), stretched onto the replayed target's samples, W
// kept for the model's muscles. Or, from synergies given as W.csv / C.csv
// (msyn_synergy_set): the same W rows and C(t) stretched onto the target.
#ifndef MSYN_C_INIT_H
#define MSYN_C_INIT_H

#include <stddef.h>

#include "export.h"
#include "synergy_extract.h"
#include "synergy_set.h"

MSYN_BEGIN_DECLS

/// How the EMG becomes C_init.
typedef struct msyn_c_init_options {
    msyn_extract_def extract; ///< the EMG chain, NMF, N (n_synergies; 0: by VAF)
    double threshold;         ///< a throw: synergy activity above threshold x its maximum (0.1)
    double smooth;            ///< activity smoothed over this (s) (0.05)
    double min_gap;           ///< quieter stretches shorter than this (s) are bridged (0.1)
    double min_length;        ///< active stretches shorter than this (s) are no throw (0.3)
    int max_throws;           ///< throws averaged at most (256)
    /// NULL (default): the throws above. Else n_target times (s, from the EMG's
    /// first sample) at which C_init samples the extracted C(t) itself (linear
    /// between its samples, held past its ends): one recording whose EMG and
    /// motion share a clock, C(t) time-aligned with the motion, no averaging.
    const double *times;
} msyn_c_init_options;

/// The paper's extraction (msyn_default_extract_def: N by VAF 0.90) and the
/// segmentation in brackets above.
msyn_c_init_options msyn_default_c_init_options(void);

/// W and C_init for the model's muscles (owned; msyn_c_init_free).
typedef struct msyn_c_init {
    int n_synergies, n_channels, n_muscles, n_target;
    double *W_all;    ///< n_channels x N: every channel's (or given row's) weights
    double *W;        ///< n_muscles x N: the rows feeding the model's muscles, in their order
    double *C_init;   ///< n_target x N, row k at normalised time k / (n_target - 1)
    double vaf;       ///< of the extraction (NAN for given synergies)
    double rate;      ///< Hz of the extracted C(t) (0 for given synergies)
    int throws_found; ///< throws averaged (0 for given synergies)
} msyn_c_init;

/// raw: n_channels x n_samples at fs, channel-major (raw[c * n_samples + t]);
/// muscle_channel[i]: the channel feeding model muscle i (n_muscles of them);
/// n_target >= 2 samples of C_init. 0 or a negative code with a message
/// (MSYN_EINVAL: bad arguments, a time that is not finite, or no throw found
/// in the synergy activity).
int msyn_c_init_from_emg(const double *raw, int n_channels, int n_samples, double fs,
                         const int *muscle_channel, int n_muscles, int n_target,
                         const msyn_c_init_options *opt, msyn_c_init *out, char *err,
                         size_t err_len);
/// Given synergies with C(t) (at least two samples): muscle_row[i] the set's
/// row of model muscle i; C(t) over its whole span stretched (linearly) onto
/// n_target >= 2 samples. 0 or a negative code with a message.
int msyn_c_init_from_set(const msyn_synergy_set *set, const int *muscle_row, int n_muscles,
                         int n_target, msyn_c_init *out, char *err, size_t err_len);
/// Free what the calls made and zero it.
void msyn_c_init_free(msyn_c_init *c);

MSYN_END_DECLS

#endif
