#include "skeleton_bodies.h"

#include <stdlib.h>
#include <string.h>

#include "errors.h"

static const char *const driven[3] = {"r_upper_arm", "r_forearm", "r_hand"};

int skeleton_bodies_init(run_bodies *rb, const msyn_skeleton *sk, int ghost,
                         const msyn_gltf_body *props, int n_props, const char *const *curves,
                         int n_curves, const int act_curve[3])
{
    int ns = sk->n_bodies, n = ns * (ghost ? 2 : 1) + n_props;
    msyn_gltf_body *b = calloc((size_t)n, sizeof *b);
    if (!b)
        return MSYN_ENOMEM;
    for (int i = 0; i < ns; i++) {
        b[i] = msyn_gltf_body_from_spec(sk->spec + i);
        for (int j = 0; j < 3 && act_curve; j++)
            if (!strcmp(b[i].name, driven[j]))
                b[i].activation_curve = act_curve[j];
        run_bodies_paint(b + i);
        if (ghost) {
            b[ns + i] = b[i];
            snprintf(b[ns + i].name, sizeof b[ns + i].name, "rec_%.58s", sk->spec[i].name);
            b[ns + i].group = MSYN_GLTF_RECORDED;
            b[ns + i].activation_curve = -1;
            run_bodies_paint(b + ns + i);
        }
    }
    for (int i = 0; i < n_props; i++)
        b[n - n_props + i] = props[i];
    int rc = run_bodies_init(rb, b, n, curves, n_curves, 3);
    free(b);
    return rc;
}

void skeleton_bodies_sample(const msyn_skeleton *sk, double *pos, double *quat)
{
    msyn_gltf_sample_bodies(sk->body, sk->n_bodies, pos, quat);
}

static void pose(msyn_skeleton *sk, double *q, const int *flex, int n_flex, const double *qf)
{
    for (int j = 0; j < n_flex; j++)
        q[flex[j]] = qf[j];
    msyn_skeleton_set_pose(sk, q, NULL);
}

int skeleton_bodies_add_posed(run_bodies *rb, msyn_skeleton *sk, const msyn_signal *kin,
                              double t_kin, const int *flex, int n_flex, const double *q_sim,
                              const double *q_rec, double t_out, const double *props_pos,
                              const double *props_quat, const double *curves)
{
    int nb = rb->n_bodies, ns = sk->n_bodies, ghost = q_rec != NULL, n_props = nb - ns * (1 + ghost);
    double *q = calloc((size_t)sk->n_dof, sizeof *q), *pos = calloc((size_t)nb, 7 * sizeof(double));
    if (!q || !pos) {
        free(q), free(pos);
        return MSYN_ENOMEM;
    }
    double *quat = pos + 3 * nb;
    int cursor = 0;
    if (kin)
        msyn_signal_at(kin, t_kin, q, &cursor);
    pose(sk, q, flex, n_flex, q_sim);
    skeleton_bodies_sample(sk, pos, quat);
    if (ghost) {
        pose(sk, q, flex, n_flex, q_rec);
        skeleton_bodies_sample(sk, pos + 3 * ns, quat + 4 * ns);
        for (int i = 0; i < ns; i++)
            pos[3 * (ns + i) + 1] += SKELETON_GHOST_DY;
    }
    for (int i = 0; i < n_props; i++) {
        int b = nb - n_props + i;
        for (int k = 0; k < 3; k++)
            pos[3 * b + k] = props_pos ? props_pos[3 * i + k] : 0;
        for (int k = 0; k < 4; k++)
            quat[4 * b + k] = props_quat ? props_quat[4 * i + k] : k == 0;
    }
    int rc = run_bodies_add(rb, t_out, pos, quat, curves);
    free(q), free(pos);
    return rc;
}
