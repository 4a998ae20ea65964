// libFuzzer: synergy files, W.csv (muscle rows, label column) and C.csv
// (time_s, c1..cN) through msyn_synergy_set_read. The input is W, then
// optionally a NUL byte and C; a set that loads is selected and written back.
#include "errors.h"
#include "fuzz.h"
#include "synergy_set.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const uint8_t *nul = memchr(data, 0, size);
    size_t wn = nul ? (size_t)(nul - data) : size;
    const char *wp = fuzz_file(0, "_W.csv", data, wn);
    const char *cp = nul ? fuzz_file(1, "_C.csv", nul + 1, size - wn - 1) : NULL;
    char err[512];
    msyn_synergy_set s;
    int rc = msyn_synergy_set_read(&s, wp, cp, err, sizeof err);
    remove(wp);
    if (cp)
        remove(cp);
    if (rc) {
        FUZZ_CHECK(rc == MSYN_EPARSE || rc == MSYN_EIO || rc == MSYN_ENOMEM);
        return 0;
    }
    int m = s.n_muscles, k = s.n_synergies, T = s.n_samples;
    FUZZ_CHECK(m >= 1 && k >= 1 && T >= 0 && (T > 0) == (cp != NULL));
    for (size_t i = 0; i < (size_t)m * (size_t)k; i++)
        FUZZ_CHECK(isfinite(s.W[i]) && s.W[i] >= 0.0);
    for (int t = 0; t < T; t++)
        FUZZ_CHECK(t == 0 || s.time[t] > s.time[t - 1]);
    for (size_t i = 0; i < (size_t)k * (size_t)T; i++)
        FUZZ_CHECK(isfinite(s.C[i]) && s.C[i] >= 0.0);
    for (int i = 0; i < m; i++)
        for (int j = 0; j < i; j++)
            FUZZ_CHECK(strcmp(s.muscles[i], s.muscles[j]) != 0);

    // Keep the last muscle under a new name, write it, read it back.
    const char *keep[1] = {s.muscles[m - 1]}, *as[1] = {"kept"};
    msyn_synergy_set one;
    FUZZ_CHECK(msyn_synergy_set_select(&s, keep, as, 1, &one, err, sizeof err) == 0);
    const char *w2 = fuzz_path(2, "_W.csv"), *c2 = fuzz_path(3, "_C.csv");
    FUZZ_CHECK(msyn_synergy_set_write(&one, w2, T ? c2 : NULL, err, sizeof err) == 0);
    msyn_synergy_set back;
    rc = msyn_synergy_set_read(&back, w2, T ? c2 : NULL, err, sizeof err);
    if (rc)
        fprintf(stderr, "re-read: %s\n", err);
    FUZZ_CHECK(rc == 0 && back.n_muscles == 1 && back.n_synergies == k && back.n_samples == T);
    FUZZ_CHECK(strcmp(back.muscles[0], "kept") == 0);
    msyn_synergy_set_free(&back);
    msyn_synergy_set_free(&one);
    msyn_synergy_set_free(&s);
    remove(w2);
    remove(c2);
    return 0;
}
