#include "marker_map.h"
#include "errors.h"
#include "rotation.h"
#include "text_file.h"

#include <json-c/json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int read_fields(const char *path, json_object *root, msyn_marker_map *m, char *err, size_t n)
{
    json_object_object_foreach(root, key, val)
    {
        if (!strcmp(key, "markers")) {
            if (!json_object_is_type(val, json_type_object))
                return msyn_fail(err, n, MSYN_EINVAL, "%s: markers: must be an object", path);
            json_object_object_foreach(val, lm, lab)
            {
                int k = 0;
                while (k < MSYN_LM_COUNT && strcmp(lm, msyn_landmark_names[k]))
                    k++;
                if (!strcmp(lm, "T1") || !strcmp(lm, "T10")) // the usual stand-ins for C7 and T8
                    k = lm[2] ? MSYN_LM_T8 : MSYN_LM_C7;
                if (k == MSYN_LM_COUNT)
                    return msyn_fail(
                        err, n, MSYN_EINVAL,
                        "%s: markers.%s: not a landmark (STER XIPH C7|T1 T8|T10 AC EL EM RS US "
                        "MCP2 MCP5 GH)",
                        path, lm);
                if (m->label[k][0])
                    return msyn_fail(err, n, MSYN_EINVAL, "%s: markers.%s: %s is given twice", path, lm,
                                     msyn_landmark_names[k]);
                const char *s =
                    json_object_is_type(lab, json_type_string) ? json_object_get_string(lab) : NULL;
                if (!s || !*s || strlen(s) >= MSYN_C3D_LABEL)
                    return msyn_fail(err, n, MSYN_EINVAL,
                                     "%s: markers.%s: must be a point label (1..%d characters)", path,
                                     lm, MSYN_C3D_LABEL - 1);
                snprintf(m->label[k], MSYN_C3D_LABEL, "%s", s);
            }
        } else if (!strcmp(key, "max_gap_frames")) {
            if (!json_object_is_type(val, json_type_int) || json_object_get_int(val) < 0 ||
                json_object_get_int(val) > 1000)
                return msyn_fail(err, n, MSYN_EINVAL, "%s: max_gap_frames: must be an integer 0..1000",
                                 path);
            m->max_gap = json_object_get_int(val);
        } else if (!strcmp(key, "gh_below_ac_m")) {
            double v = json_object_get_double(val);
            if (!json_object_is_type(val, json_type_double) && !json_object_is_type(val, json_type_int))
                v = NAN;
            if (!(v >= 0 && v <= 0.2))
                return msyn_fail(err, n, MSYN_EINVAL, "%s: gh_below_ac_m: must be a number 0..0.2 (m)",
                                 path);
            m->gh_below_ac = v;
        } else if (!strcmp(key, "lab_up")) {
            const char *s =
                json_object_is_type(val, json_type_string) ? json_object_get_string(val) : "";
            if (strcmp(s, "+Z") && strcmp(s, "+Y"))
                return msyn_fail(err, n, MSYN_EINVAL, "%s: lab_up: must be \"+Z\" or \"+Y\"", path);
            m->lab_up = s[1] == 'Z' ? 2 : 1;
        } else if (strcmp(key, "comment")) {
            return msyn_fail(
                err, n, MSYN_EINVAL,
                "%s: %s: unknown field (markers, max_gap_frames, gh_below_ac_m, lab_up, comment)", path,
                key);
        }
    }
    for (int k = 0; k < MSYN_LM_GH; k++)
        if (!m->label[k][0])
            return msyn_fail(err, n, MSYN_EINVAL,
                             "%s: markers.%s: missing (every landmark but GH is needed)", path,
                             msyn_landmark_names[k]);
    return 0;
}

int msyn_marker_map_read(const char *path, msyn_marker_map *m, char *err, size_t n)
{
    memset(m, 0, sizeof *m);
    m->max_gap = MSYN_MARKER_MAP_MAX_GAP, m->gh_below_ac = 0.05, m->lab_up = 2;
    int rc = 0;
    char *buf = msyn_read_text_file(path, "JSON", err, n, &rc);
    if (!buf)
        return rc;
    enum json_tokener_error jerr;
    json_object *root = json_tokener_parse_verbose(buf, &jerr);
    free(buf);
    if (!root)
        return msyn_fail(err, n, MSYN_EPARSE, "%s: JSON syntax error: %s", path,
                         json_tokener_error_desc(jerr));
    if (!json_object_is_type(root, json_type_object))
        rc = msyn_fail(err, n, MSYN_EPARSE, "%s: the top level must be an object", path);
    else
        rc = read_fields(path, root, m, err, n);
    json_object_put(root);
    return rc;
}

// Metres per point unit (POINT:UNITS), or 0 if unknown.
static double unit_scale(const char *units)
{
    return !strcasecmp(units, "mm")   ? 1e-3
           : !strcasecmp(units, "cm") ? 1e-2
           : !strcasecmp(units, "m")  ? 1
                                      : 0;
}

// Landmark trajectories (n x COUNT x 3, metres, lab axes), gaps filled.
static int landmarks(const msyn_c3d *c, const msyn_marker_map *m, const char *cp, const char *mp,
                     double *lm, int *has_gh, int *filled, char *err, size_t n)
{
    double s = unit_scale(c->point_units);
    if (s == 0)
        return msyn_fail(err, n, MSYN_EINVAL, "%s: parameter POINT:UNITS: '%s' is not mm, cm or m", cp,
                         c->point_units);
    *has_gh = m->label[MSYN_LM_GH][0] != '\0';
    for (int k = 0; k < MSYN_LM_COUNT; k++) {
        if (k == MSYN_LM_GH && !*has_gh)
            continue;
        int p = msyn_c3d_find_point(c, m->label[k]);
        if (p < 0)
            return msyn_fail(err, n, MSYN_EINVAL, "%s: markers.%s: '%s' is not a point label of %s", mp,
                             msyn_landmark_names[k], m->label[k], cp);
        double *y = lm + 3 * k;
        filled[k] = 0;
        for (int f = 0; f < c->n_frames; f++) {
            int missing = 0;
            for (int d = 0; d < 3; d++) {
                y[(size_t)f * 3 * MSYN_LM_COUNT + d] =
                    c->points[((size_t)f * c->n_points + p) * 3 + d] * s;
                missing |= isnan(y[(size_t)f * 3 * MSYN_LM_COUNT + d]);
            }
            filled[k] += missing;
        }
        for (int d = 0; d < 3; d++) {
            int g0, gl;
            if (msyn_fill_gaps(y + d, c->n_frames, 3 * MSYN_LM_COUNT, m->max_gap, &g0, &gl))
                return msyn_fail(err, n, MSYN_EINVAL,
                                 "%s: %s (%s): missing in frames %d..%d (%d frames%s); gaps of up to %d "
                                 "frames inside the recording are filled (%s: max_gap_frames)",
                                 cp, c->point_label[p], msyn_landmark_names[k], c->first_frame + g0,
                                 c->first_frame + g0 + gl - 1, gl,
                                 g0 == 0 || g0 + gl == c->n_frames ? ", at an end of the recording" : "",
                                 m->max_gap, mp);
        }
    }
    return 0;
}

int msyn_arm_motion_from_c3d(const msyn_c3d *c, const msyn_marker_map *m, const char *cp, const char *mp,
                             msyn_arm_motion *out, char *err, size_t n)
{
    memset(out, 0, sizeof *out);
    size_t nf = (size_t)c->n_frames;
    double *lm = malloc(sizeof(double) * 3 * MSYN_LM_COUNT * (nf ? nf : 1));
    out->q = malloc(sizeof(double) * MSYN_ISB_DOF * (nf ? nf : 1));
    out->root = malloc(sizeof(double) * 3 * (nf ? nf : 1));
    int has_gh = 0, rc = 0;
    if (!lm || !out->q || !out->root)
        rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    else
        rc = landmarks(c, m, cp, mp, lm, &has_gh, out->filled, err, n);
    // Lab -> skeleton axes (x forward, y left, z up): with +Y up, z = Y, x = X, y = -Z.
    static const double up_z[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, up_y[9] = {1, 0, 0, 0, 0, -1, 0, 1, 0};
    const double *L = m->lab_up == 1 ? up_y : up_z;
    static const int zyx[3] = {2, 1, 0};
    for (size_t f = 0; !rc && f < nf; f++) {
        const double *p = lm + f * 3 * MSYN_LM_COUNT;
        double T[9], U[9], F[9], H[9], R[9];
        double *q = out->q + f * MSYN_ISB_DOF, *r = out->root + 3 * f;
        if (msyn_isb_arm_angles(p, has_gh, m->gh_below_ac, f ? q - MSYN_ISB_DOF : NULL, q) ||
            msyn_isb_frames(p, has_gh, m->gh_below_ac, T, U, F, H)) {
            rc = msyn_fail(err, n, MSYN_EINVAL,
                           "%s: frame %d: landmarks coincide, a segment frame is undefined", cp,
                           c->first_frame + (int)f);
            break;
        }
        msyn_rot_mul(L, T, R);
        msyn_rot_tait_bryan(R, zyx, r);
        for (int k = 0; f && k < 3; k++)
            r[k] = msyn_unwrap_near(r[k], r[k - 3]);
    }
    free(lm);
    if (rc) {
        msyn_arm_motion_free(out);
        return rc;
    }
    out->n = c->n_frames, out->rate = c->point_rate;
    return 0;
}

void msyn_arm_motion_free(msyn_arm_motion *m)
{
    free(m->q), free(m->root);
    memset(m, 0, sizeof *m);
}
