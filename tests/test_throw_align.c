// Cutting throws out of a concatenated record and averaging them: a planted
// record of bumps with known boundaries.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "metrics.h"
#include "throw_align.h"

// One throw's two channels at normalised time tau: a wind-up and a main bump,
// equally quiet at both ends (the cut is the middle of the gap between throws).
static double shape(int ch, double tau)
{
    double c = ch ? 0.62 : 0.38, w = 0.08;
    double z = (tau - c) / w;
    return (ch ? 0.9 : 0.5) * exp(-0.5 * z * z);
}

static void planted_record(void **s)
{
    (void)s;
    enum { THROWS = 6 };
    const int len[THROWS] = {140, 160, 150, 135, 165, 150};
    int n = 0, bound[THROWS + 1];
    for (int i = 0; i < THROWS; i++)
        bound[i] = n, n += len[i];
    bound[THROWS] = n;
    double *C = calloc(2 * (size_t)n, sizeof(double));
    for (int i = 0; i < THROWS; i++)
        for (int k = 0; k < len[i]; k++)
            for (int ch = 0; ch < 2; ch++)
                C[(size_t)ch * (size_t)n + (size_t)(bound[i] + k)] =
                    (1.0 + 0.05 * (i % 3)) * shape(ch, (double)k / len[i]) + 0.002;
    msyn_segment_def d = {.threshold = 0.1, .smooth = 5, .min_gap = 10, .min_length = 30};
    int start[16], end[16];
    int k = msyn_segment_throws(C, 2, n, &d, start, end, 16);
    assert_int_equal(k, THROWS);
    for (int i = 0; i < THROWS; i++) {
        // cuts in the quiet gaps land within 3% of a throw's length of the truth
        assert_true(abs(start[i] - bound[i]) <= 0.03 * len[i] + 1);
        assert_true(abs(end[i] - bound[i + 1]) <= 0.03 * len[i] + 1);
    }
    // the average on a normalised time base is the template
    enum { M = 101 };
    double avg[M * 2], ref[M * 2];
    assert_int_equal(msyn_average_segments(C, 2, n, start, end, k, M, avg), 0);
    for (int j = 0; j < M; j++)
        for (int ch = 0; ch < 2; ch++)
            ref[j * 2 + ch] = shape(ch, j / (M - 1.0));
    for (int ch = 0; ch < 2; ch++)
        assert_true(msyn_correlation(avg + ch, 2, ref + ch, 2, M) > 0.99);
    // too small an output array is refused, and so is nonsense
    assert_true(msyn_segment_throws(C, 2, n, &d, start, end, 3) < 0);
    d.threshold = 1.5;
    assert_true(msyn_segment_throws(C, 2, n, &d, start, end, 16) < 0);
    free(C);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(planted_record)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
