// The arm's motion from markers as the pipeline reads it (see angles_csv.h).
#include "angles_csv.h"
#include "cli.h"
#include "csv_table.h"
#include "errors.h"

#include <math.h>
#include <stdio.h>

// Columns: -1 time, 0..6 arm DOF, 10..12 root yaw/pitch/roll; all angles in degrees.
static int fill(msyn_table *t, const msyn_arm_motion *mo, const int *col, const char *const *names,
                int nc)
{
    if (msyn_table_init(t, mo->n, nc, names, NULL, NULL))
        return MSYN_ENOMEM;
    for (int r = 0; r < mo->n; r++)
        for (int c = 0; c < nc; c++)
            t->data[(size_t)r * nc + c] = col[c] < 0 ? r / mo->rate
                                          : col[c] < 10
                                              ? mo->q[(size_t)r * MSYN_ISB_DOF + col[c]] * 180 / M_PI
                                              : mo->root[(size_t)r * 3 + col[c] - 10] * 180 / M_PI;
    return 0;
}

int msyn_angles_write(const msyn_arm_motion *mo, const char *out, const char *kin, const char *cmd)
{
    static const char *const tn[] = {"time_s", "shoulder_flexion_deg", "elbow_flexion_deg",
                                     "wrist_flexion_deg"};
    static const int tc[] = {-1, MSYN_ISB_SH_FLEX, MSYN_ISB_EL_FLEX, MSYN_ISB_WR_FLEX};
    static const char *const kn[] = {"time_s",
                                     "root_yaw_deg",
                                     "root_pitch_deg",
                                     "root_roll_deg",
                                     "r_shoulder_abduction_deg",
                                     "r_shoulder_internal_rotation_deg",
                                     "r_elbow_pronation_deg",
                                     "r_wrist_radial_deviation_deg"};
    static const int kc[] = {
        -1, 10, 11, 12, MSYN_ISB_SH_ABD, MSYN_ISB_SH_ROT, MSYN_ISB_EL_PRON, MSYN_ISB_WR_DEV};
    msyn_table t = {0}, k = {0};
    char err[512];
    int status = MSYN_EXIT_OK;
    if (fill(&t, mo, tc, tn, 4) || (kin && fill(&k, mo, kc, kn, 8)))
        fprintf(stderr, "msyn %s: out of memory\n", cmd), status = MSYN_EXIT_INTERNAL;
    else if (msyn_table_write(out, &t, 9, err, sizeof err) ||
             (kin && msyn_table_write(kin, &k, 9, err, sizeof err)))
        fprintf(stderr, "msyn %s: %s\n", cmd, err), status = MSYN_EXIT_BAD_INPUT;
    msyn_table_free(&t), msyn_table_free(&k);
    return status;
}

