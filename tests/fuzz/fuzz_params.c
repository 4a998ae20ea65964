// libFuzzer: muscle parameter files (JSON) through msyn_param_set_read; a set
// that loads is written back and must read back the same.
#include "errors.h"
#include "fuzz.h"
#include "param_file.h"

#include <math.h>

static int close_to(double a, double b)
{
    return fabs(a - b) <= 1e-12 * fmax(1.0, fmax(fabs(a), fabs(b)));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *p = fuzz_file(0, ".json", data, size);
    char err[512];
    static msyn_param_set ps, back;
    int rc = msyn_param_set_read(p, &ps, err, sizeof err);
    remove(p);
    if (rc) {
        FUZZ_CHECK(rc == MSYN_EPARSE || rc == MSYN_EINVAL || rc == MSYN_EIO);
        FUZZ_CHECK(strncmp(err, p, strlen(p)) == 0);
        return 0;
    }
    FUZZ_CHECK(ps.n_muscles >= 1 && ps.n_muscles <= MSYN_PARAMS_MAX_MUSCLES);
    const char *q = fuzz_path(1, ".json");
    FUZZ_CHECK(msyn_param_set_write(q, &ps, err, sizeof err) == 0);
    rc = msyn_param_set_read(q, &back, err, sizeof err);
    remove(q);
    if (rc)
        fprintf(stderr, "re-read: %s\n", err);
    FUZZ_CHECK(rc == 0 && back.n_muscles == ps.n_muscles);
    FUZZ_CHECK(close_to(back.activation.tau_ne, ps.activation.tau_ne) &&
               close_to(back.activation.tau_act, ps.activation.tau_act) &&
               close_to(back.activation.tau_deact, ps.activation.tau_deact));
    for (int i = 0; i < ps.n_muscles; i++) {
        const msyn_muscle_def *a = &ps.muscles[i], *b = &back.muscles[i];
        FUZZ_CHECK(!strcmp(ps.names[i], back.names[i]) && !strcmp(ps.joints[i], back.joints[i]));
        FUZZ_CHECK(close_to(a->f0, b->f0) && close_to(a->l_opt, b->l_opt) &&
                   close_to(a->l_tendon, b->l_tendon) && close_to(a->l_rest, b->l_rest) &&
                   close_to(a->moment_arm, b->moment_arm) && close_to(a->q_rest, b->q_rest) &&
                   close_to(a->v_max, b->v_max) && close_to(a->moment_arm_slope, b->moment_arm_slope) &&
                   a->curves == b->curves);
    }
    return 0;
}
