// A run folder's bodies: bodies.json (shapes, looks, groups, curve names) and
// bodies.csv (poses and curves per sample), the files `msyn export` and
// `msyn view` read (see gltf_export.h).
#include "gltf_export.h"

#include <json-c/json.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv_table.h"
#include "errors.h"
#include "json_file.h"

static const char *const shape_names[] = {"capsule", "box", "sphere", "cylinder"};
static const char *const group_names[] = {"simulated", "recorded", "prop"};

static json_object *vec(const double *v, int n)
{
    json_object *a = json_object_new_array();
    for (int i = 0; i < n; i++)
        json_object_array_add(a, json_object_new_double(v[i]));
    return a;
}

static const char *const pose_cols[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};

int msyn_gltf_write_run(const msyn_gltf_motion *m, const char *dir, char *err, size_t err_len)
{
    char path[4200];
    int check = msyn_gltf_check(m, err, err_len);
    if (check)
        return check;
    json_object *root = json_object_new_object(), *bodies = json_object_new_array(),
                *curves = json_object_new_array();
    json_object_object_add(root, "format", json_object_new_string("msyn bodies 1"));
    json_object_object_add(root, "poses", json_object_new_string("bodies.csv"));
    json_object_object_add(root, "y_up", json_object_new_boolean(m->y_up));
    json_object_object_add(root, "ball",
                           m->ball >= 0 ? json_object_new_string(m->body[m->ball].name) : NULL);
    for (int b = 0; b < m->n_bodies; b++) {
        const msyn_gltf_body *s = m->body + b;
        json_object *o = json_object_new_object();
        json_object_object_add(o, "name", json_object_new_string(s->name));
        json_object_object_add(o, "shape", json_object_new_string(shape_names[s->shape]));
        json_object_object_add(o, "size", vec(s->size, 3));
        json_object_object_add(o, "offset", vec(s->offset, 3));
        json_object_object_add(o, "offset_quat", vec(s->offset_quat, 4));
        json_object_object_add(o, "color", vec(s->color, 4));
        json_object_object_add(o, "group", json_object_new_string(group_names[s->group]));
        json_object_object_add(o, "activation",
                               s->activation_curve >= 0
                                   ? json_object_new_string(m->curve_name[s->activation_curve])
                                   : NULL);
        json_object_array_add(bodies, o);
    }
    for (int c = 0; c < m->n_curves; c++)
        json_object_array_add(curves, json_object_new_string(m->curve_name[c]));
    json_object_object_add(root, "bodies", bodies);
    json_object_object_add(root, "curves", curves);
    json_object_object_add(root, "n_flexion", json_object_new_int(m->n_flexion));
    snprintf(path, sizeof path, "%s/bodies.json", dir);
    int rc = msyn_json_write_file(path, root, err, err_len);
    json_object_put(root);
    if (rc)
        return rc;
    int cols = 1 + 7 * m->n_bodies + m->n_curves;
    char (*names)[MSYN_GLTF_NAME + 4] = malloc(sizeof *names * (size_t)cols);
    const char **cn = malloc(sizeof *cn * (size_t)cols);
    msyn_table t = {0};
    rc = names && cn ? 0 : MSYN_ENOMEM;
    for (int c = 0; !rc && c < cols; c++) {
        if (c == 0)
            snprintf(names[c], sizeof names[c], "time_s");
        else if (c <= 7 * m->n_bodies)
            snprintf(names[c], sizeof names[c], "%.60s_%s", m->body[(c - 1) / 7].name, pose_cols[(c - 1) % 7]);
        else
            snprintf(names[c], sizeof names[c], "%s", m->curve_name[c - 1 - 7 * m->n_bodies]);
        cn[c] = names[c];
    }
    if (!rc)
        rc = msyn_table_init(&t, m->n_samples, cols, cn, NULL, NULL);
    for (int k = 0; !rc && k < m->n_samples; k++) {
        double *row = t.data + (size_t)k * (size_t)cols;
        size_t nb = (size_t)m->n_bodies;
        row[0] = m->time[k];
        for (size_t b = 0; b < nb; b++) {
            memcpy(row + 1 + 7 * b, m->pos + 3 * (nb * (size_t)k + b), sizeof(double) * 3);
            memcpy(row + 4 + 7 * b, m->quat + 4 * (nb * (size_t)k + b), sizeof(double) * 4);
        }
        if (m->n_curves > 0) // a run without curves may have none (curve NULL)
            memcpy(row + 1 + 7 * nb, m->curve + (size_t)m->n_curves * (size_t)k,
                   sizeof(double) * (size_t)m->n_curves);
    }
    snprintf(path, sizeof path, "%s/bodies.csv", dir);
    if (!rc)
        rc = msyn_table_write(path, &t, 7, err, err_len);
    else
        msyn_fail(err, err_len, rc, "%s: out of memory", dir);
    msyn_table_free(&t);
    free(names), free(cn);
    return rc;
}

