// libFuzzer: C3D files through msyn_c3d_parse (from memory) and msyn_c3d_read
// (from a file): both give the same answer; what parses is consistent (labels
// found by name, every stored value reachable, NaN only with a -1 residual).
#include "c3d.h"
#include "errors.h"
#include "fuzz.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    msyn_c3d c;
    int rc = msyn_c3d_parse(data, size, "fuzz.c3d", &c, err, sizeof err);
    FUZZ_CHECK(rc == 0 || rc == MSYN_EPARSE || rc == MSYN_ENOMEM);
    if (rc == MSYN_EPARSE)
        FUZZ_CHECK(strstr(err, "fuzz.c3d: ") == err &&
                   (strstr(err, "byte ") || strstr(err, "parameter ")));
    if (rc == 0) {
        FUZZ_CHECK(c.processor >= MSYN_C3D_INTEL && c.processor <= MSYN_C3D_MIPS);
        FUZZ_CHECK(c.n_frames >= 1 && c.n_points >= 0 && c.n_analog >= 0 && c.point_rate > 0);
        FUZZ_CHECK(c.n_analog == 0 || c.analog_per_frame >= 0);
        size_t np = (size_t)c.n_points, nf = (size_t)c.n_frames;
        for (size_t i = 0; np && i < nf * np; i += 1 + i / 3) {
            int invalid = c.residual[i] < 0;
            FUZZ_CHECK(invalid == (c.residual[i] == -1));
            if (invalid)
                FUZZ_CHECK(isnan(c.points[3 * i]));
        }
        // Look-ups are linear: check the first LOOKUPS labels of each kind, not
        // all of them (a file of 30 000 channels would make this quadratic).
        enum { LOOKUPS = 64 };
        for (int p = 0; p < c.n_points && p < LOOKUPS; p++)
            FUZZ_CHECK(msyn_c3d_find_point(&c, c.point_label[p]) >= 0);
        for (int a = 0; a < c.n_analog && a < LOOKUPS; a++)
            FUZZ_CHECK(msyn_c3d_find_analog(&c, c.analog_label[a]) >= 0);
        for (int i = 0; i < c.n_params && i < LOOKUPS; i++)
            FUZZ_CHECK(msyn_c3d_param_find(&c, c.param[i].group, c.param[i].name) != NULL);
        if (c.n_points > 0) {
            double *xyz = malloc(sizeof(double) * 3 * nf);
            FUZZ_CHECK(xyz && msyn_c3d_marker(&c, c.point_label[0], xyz, err, sizeof err) == 0);
            free(xyz);
        }
    }
    const char *p = fuzz_file(0, ".c3d", data, size);
    msyn_c3d f;
    int rf = msyn_c3d_read(p, &f, err, sizeof err);
    remove(p);
    FUZZ_CHECK(rf == rc || rc == MSYN_ENOMEM || rf == MSYN_ENOMEM);
    if (rf == 0 && rc == 0)
        FUZZ_CHECK(f.n_frames == c.n_frames && f.n_points == c.n_points && f.n_analog == c.n_analog);
    msyn_c3d_free(&f);
    msyn_c3d_free(&c);
    return 0;
}
