// A named set of synergies: W with its muscle names and, optionally, C(t) with
// its times, as the W.csv / C.csv files of the design; and the mapping of
// channel or muscle names onto rows (extract from all channels, keep the model's).
#ifndef MSYN_SYNERGY_SET_H
#define MSYN_SYNERGY_SET_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// W (n_muscles x n_synergies) with names; C (n_synergies x n_samples) with times, or none.
typedef struct msyn_synergy_set {
    int n_muscles, n_synergies, n_samples; ///< n_samples 0 when there is no C
    char **muscles;                        ///< n_muscles names (owned)
    double *W;                             ///< row-major, W[i * n_synergies + j]
    double *time;                          ///< n_samples times in s, or NULL
    double *C;                             ///< row-major, C[j * n_samples + t], or NULL
} msyn_synergy_set;

/// Allocate a zeroed set with copies of the names (n_samples 0: no C); 0 or MSYN_ENOMEM/EINVAL.
int msyn_synergy_set_init(msyn_synergy_set *s, int n_muscles, int n_synergies, int n_samples,
                          const char *const *muscles);
/// Free everything the set owns and zero it.
void msyn_synergy_set_free(msyn_synergy_set *s);
/// Write W to w_path ("muscle,w1..wN") and, if c_path and C, C to c_path ("time_s,c1..cN").
int msyn_synergy_set_write(const msyn_synergy_set *s, const char *w_path, const char *c_path,
                           char *err, size_t err_len);
/// Read W.csv and optionally C.csv (c_path NULL: none); values must be >= 0, N must agree.
int msyn_synergy_set_read(msyn_synergy_set *s, const char *w_path, const char *c_path, char *err,
                          size_t err_len);
/// index[i] = position of want[i] in have[0..n_have); MSYN_EINVAL naming the first unknown or
/// repeated name.
int msyn_name_map(const char *const *have, int n_have, const char *const *want, int n_want,
                  int *index, char *err, size_t err_len);
/// A new set holding only the rows named in keep, in that order, renamed as[i] if as is not NULL
/// (a channel -> model muscle mapping); C and times are copied as they are.
int msyn_synergy_set_select(const msyn_synergy_set *s, const char *const *keep,
                            const char *const *as, int n_keep, msyn_synergy_set *out, char *err,
                            size_t err_len);
/// Split a comma-separated list into *names (one allocation; free(*names)); blanks trimmed.
int msyn_split_names(const char *list, char ***names, int *n);

MSYN_END_DECLS

#endif
