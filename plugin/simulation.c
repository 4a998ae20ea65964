#include "simulation.h"

#include <math.h>
#include <stdlib.h>

void msyn_signal_at(const msyn_signal *s, double t, double *out, int *cursor)
{
    int n = s->n_samples, c = s->n_channels, k = *cursor;
    if (k < 0 || k >= n)
        k = 0;
    while (k > 0 && s->time[k] > t) // walk from the last position: O(1) for steady t
        k--;
    while (k + 1 < n && s->time[k + 1] <= t)
        k++;
    *cursor = k;
    const double *a = s->value + (size_t)k * (size_t)c;
    if (t <= s->time[0] || k + 1 >= n || s->hold) {
        for (int j = 0; j < c; j++)
            out[j] = a[j];
        return;
    }
    const double *b = a + c;
    double w = (t - s->time[k]) / (s->time[k + 1] - s->time[k]);
    for (int j = 0; j < c; j++)
        out[j] = a[j] + w * (b[j] - a[j]);
}

msyn_sim_options msyn_default_sim_options(void)
{
    return (msyn_sim_options){.dt = 0.001, .duration = 0.0, .rate = 100.0, .max_rate = 100.0,
                              .drive = MSYN_DRIVE_ACTIVATIONS, .synergy_as_excitation = 0};
}

static int check(const msyn_model *m, const msyn_signal *in, const msyn_sim_options *o, char *err,
                 size_t n)
{
    if (!(o->dt > 0.0) || !isfinite(o->dt))
        return msyn_fail(err, n, MSYN_EINVAL, "time step %g s must be > 0", o->dt);
    if (!(o->duration >= 0.0) || !isfinite(o->duration))
        return msyn_fail(err, n, MSYN_EINVAL, "duration %g s must be >= 0", o->duration);
    if (!(o->rate > 0.0) || o->rate * o->dt > 1.0 + 1e-9)
        return msyn_fail(err, n, MSYN_EINVAL, "output rate %g Hz must be > 0 and <= 1/dt", o->rate);
    int want = o->drive == MSYN_DRIVE_SYNERGIES ? m->n_synergies : m->n_muscles;
    if (o->drive == MSYN_DRIVE_SYNERGIES && !m->W)
        return msyn_fail(err, n, MSYN_EINVAL, "synergy drive but the model has no W");
    if (!in || in->n_samples < 1 || in->n_channels != want)
        return msyn_fail(err, n, MSYN_EINVAL, "input has %d channels, the model needs %d",
                         in ? in->n_channels : 0, want);
    return 0;
}

int msyn_simulate(const msyn_model *m, msyn_state *st, msyn_rig *rig, const msyn_signal *in,
                  const msyn_sim_options *o, msyn_sim_record record, void *rctx, char *err, size_t n)
{
    int rc = check(m, in, o, err, n);
    if (rc)
        return rc;
    double *u = malloc(sizeof(double) * (size_t)in->n_channels);
    if (!u)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    long steps = lround(o->duration / o->dt);
    double sample_every = 1.0 / o->rate, next_sample = 0.0;
    int cursor = 0;
    for (long s = 0; s <= steps && !rc; s++) {
        double t = s * o->dt;
        msyn_signal_at(in, t, u, &cursor);
        if (o->drive == MSYN_DRIVE_ACTIVATIONS)
            msyn_set_activations(st, u);
        else if (o->drive == MSYN_DRIVE_EXCITATIONS)
            msyn_set_excitations(st, u);
        else
            msyn_set_synergy_coeffs(m, st, u, o->synergy_as_excitation ? MSYN_INPUT_EXCITATION
                                                                       : MSYN_INPUT_ACTIVATION);
        if (rig->before_step && (rc = rig->before_step(rig->ctx, t, o->dt)) != 0)
            break;
        if (msyn_apply(m, st, o->dt)) {
            rc = msyn_fail(err, n, MSYN_EDIVERGED, "t = %.4f s: a muscle force is not finite", t);
            break;
        }
        int worst = -1; // the DOF furthest past the bound (or not finite) is the one named
        double worst_rate = 0.0;
        for (int k = 0; k < rig->n_dofs; k++) {
            double q = dJointGetHingeAngle(rig->dof[k]), qd = dJointGetHingeAngleRate(rig->dof[k]);
            double over = isfinite(q) && isfinite(qd) ? fabs(qd) : INFINITY;
            if (over > o->max_rate && (worst < 0 || over > fabs(worst_rate)))
                worst = k, worst_rate = isfinite(over) ? qd : NAN;
        }
        if (worst >= 0)
            rc = msyn_fail(err, n, MSYN_EDIVERGED,
                           "t = %.4f s: joint %s diverged (rate %g rad/s, bound %g)", t,
                           rig->dof_name[worst] ? rig->dof_name[worst] : "?", worst_rate, o->max_rate);
        if (rc)
            break;
        // outputs at t describe the state msyn_apply just read and computed
        if (t >= next_sample - 1e-9 * o->dt) {
            if (record && (rc = record(rctx, t, m, st, rig)) != 0)
                break;
            next_sample += sample_every;
        }
        if (s < steps)
            dWorldStep(rig->world, o->dt);
    }
    free(u);
    return rc;
}
