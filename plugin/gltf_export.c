// glTF 2.0 .glb writer: meshes from shapes, one animation of every body's
// translation and rotation, JSON by json-c (see gltf_export.h).
#include "gltf_export.h"

#include <json-c/json.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_write.h"
#include "errors.h"
#include "rotation.h"

enum { RING = 16, HALF_RINGS = 6 };
enum { GL_FLOAT = 5126, GL_USHORT = 5123, GL_ARRAY = 34962, GL_ELEMENTS = 34963 };

// The binary chunk being filled, and the JSON arrays it is described by.
typedef struct glb {
    unsigned char *bin;
    size_t len, cap;
    json_object *views, *accessors;
    int failed;
} glb;

static void bin_put(glb *g, const void *p, size_t n)
{
    size_t need = (g->len + n + 3) & ~(size_t)3;
    if (g->failed)
        return;
    if (need > g->cap) {
        size_t cap = g->cap ? g->cap : 4096;
        while (cap < need)
            cap *= 2;
        unsigned char *b = realloc(g->bin, cap);
        if (!b) {
            g->failed = 1;
            return;
        }
        g->bin = b, g->cap = cap;
    }
    memcpy(g->bin + g->len, p, n);
    memset(g->bin + g->len + n, 0, need - g->len - n);
    g->len = need;
}

static json_object *float_array(const float *v, int n)
{
    json_object *a = json_object_new_array();
    for (int i = 0; i < n; i++)
        json_object_array_add(a, json_object_new_double(v[i]));
    return a;
}

static const char *type_name(int comps)
{
    return comps == 1 ? "SCALAR" : comps == 2 ? "VEC2" : comps == 3 ? "VEC3" : "VEC4";
}

// A float accessor of count elements of comps components (with min/max if
// bounds), in a bufferView of its own; returns its index.
static int add_floats(glb *g, const float *v, int count, int comps, int target, int bounds)
{
    size_t off = g->len, n = (size_t)count * (size_t)comps;
    bin_put(g, v, n * sizeof(float));
    json_object *view = json_object_new_object();
    json_object_object_add(view, "buffer", json_object_new_int(0));
    json_object_object_add(view, "byteOffset", json_object_new_int64((int64_t)off));
    json_object_object_add(view, "byteLength", json_object_new_int64((int64_t)(n * sizeof(float))));
    if (target)
        json_object_object_add(view, "target", json_object_new_int(target));
    json_object_array_add(g->views, view);
    json_object *acc = json_object_new_object();
    json_object_object_add(acc, "bufferView",
                           json_object_new_int((int)json_object_array_length(g->views) - 1));
    json_object_object_add(acc, "componentType", json_object_new_int(GL_FLOAT));
    json_object_object_add(acc, "count", json_object_new_int(count));
    json_object_object_add(acc, "type", json_object_new_string(type_name(comps)));
    if (bounds) {
        float lo[4], hi[4];
        for (int c = 0; c < comps; c++)
            lo[c] = hi[c] = v[c];
        for (int i = 1; i < count; i++)
            for (int c = 0; c < comps; c++) {
                float x = v[(size_t)i * (size_t)comps + (size_t)c];
                lo[c] = x < lo[c] ? x : lo[c];
                hi[c] = x > hi[c] ? x : hi[c];
            }
        json_object_object_add(acc, "min", float_array(lo, comps));
        json_object_object_add(acc, "max", float_array(hi, comps));
    }
    json_object_array_add(g->accessors, acc);
    return (int)json_object_array_length(g->accessors) - 1;
}

static int add_indices(glb *g, const uint16_t *ix, int count)
{
    size_t off = g->len;
    bin_put(g, ix, (size_t)count * sizeof *ix);
    json_object *view = json_object_new_object();
    json_object_object_add(view, "buffer", json_object_new_int(0));
    json_object_object_add(view, "byteOffset", json_object_new_int64((int64_t)off));
    json_object_object_add(view, "byteLength", json_object_new_int64((int64_t)count * 2));
    json_object_object_add(view, "target", json_object_new_int(GL_ELEMENTS));
    json_object_array_add(g->views, view);
    json_object *acc = json_object_new_object();
    json_object_object_add(acc, "bufferView",
                           json_object_new_int((int)json_object_array_length(g->views) - 1));
    json_object_object_add(acc, "componentType", json_object_new_int(GL_USHORT));
    json_object_object_add(acc, "count", json_object_new_int(count));
    json_object_object_add(acc, "type", json_object_new_string("SCALAR"));
    json_object_array_add(g->accessors, acc);
    return (int)json_object_array_length(g->accessors) - 1;
}

// --- meshes -----------------------------------------------------------------

typedef struct mesh {
    float *pos, *nrm;
    uint16_t *ix;
    int nv, ni;
} mesh;

static void vert(mesh *m, double x, double y, double z, double nx, double ny, double nz)
{
    double l = sqrt(nx * nx + ny * ny + nz * nz);
    float *p = m->pos + 3 * m->nv, *n = m->nrm + 3 * m->nv;
    p[0] = (float)x, p[1] = (float)y, p[2] = (float)z;
    n[0] = (float)(nx / l), n[1] = (float)(ny / l), n[2] = (float)(nz / l);
    m->nv++;
}

static void quad(mesh *m, int a, int b, int c, int d)
{
    uint16_t *q = m->ix + m->ni;
    q[0] = (uint16_t)a, q[1] = (uint16_t)b, q[2] = (uint16_t)c;
    q[3] = (uint16_t)a, q[4] = (uint16_t)c, q[5] = (uint16_t)d;
    m->ni += 6;
}

// Rings of RING+1 vertices (the seam repeated) from the -z pole to the +z pole:
// a sphere of radius r stretched by half_len at the equator (a capsule), or a
// cylinder with flat caps (flat = 1).
static int round_mesh(mesh *m, double r, double half_len, int flat)
{
    int rings = flat ? 4 : 2 * HALF_RINGS + 2;
    m->pos = malloc(sizeof(float) * 3 * (size_t)(rings * (RING + 1)));
    m->nrm = malloc(sizeof(float) * 3 * (size_t)(rings * (RING + 1)));
    m->ix = malloc(sizeof(uint16_t) * 6 * (size_t)(rings * RING));
    if (!m->pos || !m->nrm || !m->ix)
        return MSYN_ENOMEM;
    for (int k = 0; k < rings; k++) {
        double rr, z, nr, nz;
        if (flat) { // cap -z, side -z, side +z, cap +z (caps as cones of zero height)
            int top = k >= 2, side = k == 1 || k == 2;
            rr = r, z = top ? half_len : -half_len;
            nr = side ? 1 : 0, nz = side ? 0 : (top ? 1 : -1);
        } else {
            int hemi = k <= HALF_RINGS ? 0 : 1; // 0: -z half
            int j = hemi ? k - HALF_RINGS - 1 : k;
            double phi = hemi ? (M_PI / 2) * j / HALF_RINGS : -M_PI / 2 + (M_PI / 2) * j / HALF_RINGS;
            nr = cos(phi), nz = sin(phi);
            rr = r * nr, z = r * nz + (hemi ? half_len : -half_len);
        }
        for (int i = 0; i <= RING; i++) {
            double a = 2 * M_PI * i / RING, c = cos(a), s = sin(a);
            double nx = nr * c, ny = nr * s;
            vert(m, rr * c, rr * s, z, nx, ny, nz);
        }
    }
    int row = RING + 1;
    for (int k = 0; k + 1 < rings; k++) {
        if (flat && k != 1)
            continue;
        for (int i = 0; i < RING; i++)
            quad(m, k * row + i, k * row + i + 1, (k + 1) * row + i + 1, (k + 1) * row + i);
    }
    // Flat caps: fan each cap ring (a polygon) around its first vertex.
    if (flat)
        for (int cap = 0; cap < 2; cap++) {
            int base = cap ? 3 * row : 0;
            for (int i = 1; i + 1 < RING; i++) {
                uint16_t *t = m->ix + m->ni;
                t[0] = (uint16_t)base;
                t[1] = (uint16_t)(base + (cap ? i : i + 1));
                t[2] = (uint16_t)(base + (cap ? i + 1 : i));
                m->ni += 3;
            }
        }
    return 0;
}

static int box_mesh(mesh *m, const double side[3])
{
    m->pos = malloc(sizeof(float) * 3 * 24);
    m->nrm = malloc(sizeof(float) * 3 * 24);
    m->ix = malloc(sizeof(uint16_t) * 36);
    if (!m->pos || !m->nrm || !m->ix)
        return MSYN_ENOMEM;
    double h[3] = {side[0] / 2, side[1] / 2, side[2] / 2};
    for (int ax = 0; ax < 3; ax++)
        for (int sg = -1; sg <= 1; sg += 2) {
            int u = (ax + 1) % 3, v = (ax + 2) % 3, base = m->nv;
            static const int cu[4] = {-1, 1, 1, -1}, cv[4] = {-1, -1, 1, 1};
            for (int c = 0; c < 4; c++) {
                double p[3], n[3] = {0, 0, 0};
                p[ax] = sg * h[ax], p[u] = cu[c] * h[u], p[v] = sg * cv[c] * h[v];
                n[ax] = sg;
                vert(m, p[0], p[1], p[2], n[0], n[1], n[2]);
            }
            quad(m, base, base + 1, base + 2, base + 3);
        }
    return 0;
}

static int add_mesh(glb *g, json_object *meshes, const msyn_gltf_body *b, int material)
{
    mesh m = {0};
    int rc;
    if (b->shape == MSYN_GLTF_BOX)
        rc = box_mesh(&m, b->size);
    else if (b->shape == MSYN_GLTF_SPHERE)
        rc = round_mesh(&m, b->size[0], 0, 0);
    else
        rc = round_mesh(&m, b->size[0], b->size[1] / 2, b->shape == MSYN_GLTF_CYLINDER);
    if (!rc) {
        int p = add_floats(g, m.pos, m.nv, 3, GL_ARRAY, 1);
        int n = add_floats(g, m.nrm, m.nv, 3, GL_ARRAY, 0);
        int ix = add_indices(g, m.ix, m.ni);
        json_object *attr = json_object_new_object(), *prim = json_object_new_object();
        json_object_object_add(attr, "POSITION", json_object_new_int(p));
        json_object_object_add(attr, "NORMAL", json_object_new_int(n));
        json_object_object_add(prim, "attributes", attr);
        json_object_object_add(prim, "indices", json_object_new_int(ix));
        json_object_object_add(prim, "material", json_object_new_int(material));
        json_object *prims = json_object_new_array(), *mo = json_object_new_object();
        json_object_array_add(prims, prim);
        json_object_object_add(mo, "name", json_object_new_string(b->name));
        json_object_object_add(mo, "primitives", prims);
        json_object_array_add(meshes, mo);
    }
    free(m.pos), free(m.nrm), free(m.ix);
    return rc;
}

static json_object *material(const msyn_gltf_body *b)
{
    json_object *mat = json_object_new_object(), *pbr = json_object_new_object(),
                *col = json_object_new_array();
    for (int c = 0; c < 4; c++)
        json_object_array_add(col, json_object_new_double(b->color[c]));
    json_object_object_add(pbr, "baseColorFactor", col);
    json_object_object_add(pbr, "metallicFactor", json_object_new_double(0));
    json_object_object_add(pbr, "roughnessFactor", json_object_new_double(0.8));
    json_object_object_add(mat, "name", json_object_new_string(b->name));
    json_object_object_add(mat, "pbrMetallicRoughness", pbr);
    if (b->color[3] < 1)
        json_object_object_add(mat, "alphaMode", json_object_new_string("BLEND"));
    return mat;
}

// --- checks -----------------------------------------------------------------

int msyn_gltf_check(const msyn_gltf_motion *m, char *err, size_t n)
{
    if (!m || m->n_bodies < 1 || !m->body)
        return msyn_fail(err, n, MSYN_EINVAL, "gltf: no bodies");
    if (m->n_samples < 1 || !m->time || !m->pos || !m->quat)
        return msyn_fail(err, n, MSYN_EINVAL, "gltf: n_samples %d (at least 1 with time, pos, quat)",
                         m->n_samples);
    if (m->n_curves < 0 || (m->n_curves && (!m->curve || !m->curve_name)) || m->n_flexion < 0 ||
        m->n_flexion > m->n_curves)
        return msyn_fail(err, n, MSYN_EINVAL, "gltf: curves (%d, %d flexion) without values or names",
                         m->n_curves, m->n_flexion);
    if (m->ball < -1 || m->ball >= m->n_bodies)
        return msyn_fail(err, n, MSYN_EINVAL, "gltf: ball %d is not a body", m->ball);
    for (int k = 0; k < m->n_samples; k++) {
        if (!isfinite(m->time[k]) || (k && !(m->time[k] > m->time[k - 1])) ||
            (k && !((float)m->time[k] > (float)m->time[k - 1])))
            return msyn_fail(err, n, MSYN_EINVAL, "gltf: time[%d] = %g does not increase", k, m->time[k]);
        for (int i = 0; i < 7 * m->n_bodies; i++) {
            double v = i < 3 * m->n_bodies ? m->pos[(size_t)k * 3 * (size_t)m->n_bodies + (size_t)i]
                                           : m->quat[(size_t)k * 4 * (size_t)m->n_bodies +
                                                     (size_t)(i - 3 * m->n_bodies)];
            if (!isfinite(v))
                return msyn_fail(err, n, MSYN_EINVAL, "gltf: sample %d: pose of body %d is not finite", k,
                                 i < 3 * m->n_bodies ? i / 3 : (i - 3 * m->n_bodies) / 4);
        }
    }
    for (int b = 0; b < m->n_bodies; b++) {
        const msyn_gltf_body *s = m->body + b;
        int ok = s->shape >= MSYN_GLTF_CAPSULE && s->shape <= MSYN_GLTF_CYLINDER && s->size[0] > 0;
        if (s->shape == MSYN_GLTF_BOX)
            ok = ok && s->size[1] > 0 && s->size[2] > 0;
        if (s->shape == MSYN_GLTF_CAPSULE || s->shape == MSYN_GLTF_CYLINDER)
            ok = ok && s->size[1] >= 0;
        if (!ok)
            return msyn_fail(err, n, MSYN_EINVAL, "gltf: body %d (%s): bad shape or size", b, s->name);
        if (s->activation_curve < -1 || s->activation_curve >= m->n_curves)
            return msyn_fail(err, n, MSYN_EINVAL, "gltf: body %d (%s): activation_curve %d", b, s->name,
                             s->activation_curve);
    }
    return 0;
}

// --- the document -----------------------------------------------------------

static void unit_quat_xyzw(const double wxyz[4], float out[4])
{
    double l = sqrt(wxyz[0] * wxyz[0] + wxyz[1] * wxyz[1] + wxyz[2] * wxyz[2] + wxyz[3] * wxyz[3]);
    if (!(l > 0)) {
        out[0] = out[1] = out[2] = 0, out[3] = 1;
        return;
    }
    out[0] = (float)(wxyz[1] / l), out[1] = (float)(wxyz[2] / l), out[2] = (float)(wxyz[3] / l);
    out[3] = (float)(wxyz[0] / l);
}

static json_object *vec(const double *v, int n)
{
    json_object *a = json_object_new_array();
    for (int i = 0; i < n; i++)
        json_object_array_add(a, json_object_new_double(v[i]));
    return a;
}

static void add_channel(json_object *samplers, json_object *channels, int input, int output, int node,
                        const char *path)
{
    json_object *s = json_object_new_object(), *c = json_object_new_object(),
                *t = json_object_new_object();
    json_object_object_add(s, "input", json_object_new_int(input));
    json_object_object_add(s, "output", json_object_new_int(output));
    json_object_object_add(s, "interpolation", json_object_new_string("LINEAR"));
    json_object_array_add(samplers, s);
    json_object_object_add(t, "node", json_object_new_int(node));
    json_object_object_add(t, "path", json_object_new_string(path));
    json_object_object_add(c, "sampler", json_object_new_int((int)json_object_array_length(samplers) - 1));
    json_object_object_add(c, "target", t);
    json_object_array_add(channels, c);
}

static const char *group_name(msyn_gltf_group g)
{
    return g == MSYN_GLTF_RECORDED ? "recorded" : g == MSYN_GLTF_PROP ? "prop" : "simulated";
}

// Nodes: 0 the root, then per body its animated node and its shape's child.
static int build(glb *g, const msyn_gltf_motion *m, json_object *doc)
{
    int nb = m->n_bodies, ns = m->n_samples, rc = 0;
    json_object *nodes = json_object_new_array(), *meshes = json_object_new_array(),
                *materials = json_object_new_array(), *root_children = json_object_new_array();
    json_object_object_add(doc, "nodes", nodes);
    json_object_object_add(doc, "meshes", meshes);
    json_object_object_add(doc, "materials", materials);
    json_object *root = json_object_new_object();
    json_object_object_add(root, "name", json_object_new_string("world"));
    if (!m->y_up) { // z up -> y up: -90 degrees about x
        double q[4] = {-sqrt(0.5), 0, 0, sqrt(0.5)};
        json_object_object_add(root, "rotation", vec(q, 4));
    }
    json_object_object_add(root, "children", root_children);
    json_object_array_add(nodes, root);

    float *buf = malloc(sizeof(float) * 4 * (size_t)ns);
    if (!buf)
        return MSYN_ENOMEM;
    for (int k = 0; k < ns; k++)
        buf[k] = (float)(m->time[k] - m->time[0]);
    int input = add_floats(g, buf, ns, 1, 0, 1);
    json_object *samplers = json_object_new_array(), *channels = json_object_new_array();
    for (int b = 0; b < nb && !rc; b++) {
        const msyn_gltf_body *s = m->body + b;
        json_object_array_add(materials, material(s));
        rc = add_mesh(g, meshes, s, b);
        int body_node = 1 + 2 * b;
        json_object_array_add(root_children, json_object_new_int(body_node));
        json_object *bn = json_object_new_object(), *sn = json_object_new_object(),
                    *ch = json_object_new_array(), *ex = json_object_new_object();
        json_object_object_add(bn, "name", json_object_new_string(s->name));
        json_object_array_add(ch, json_object_new_int(body_node + 1));
        json_object_object_add(bn, "children", ch);
        const double *p0 = m->pos + 3 * (size_t)b, *q0 = m->quat + 4 * (size_t)b;
        float qf[4];
        unit_quat_xyzw(q0, qf);
        double qd[4] = {qf[0], qf[1], qf[2], qf[3]};
        json_object_object_add(bn, "translation", vec(p0, 3));
        json_object_object_add(bn, "rotation", vec(qd, 4));
        json_object_object_add(ex, "msyn_group", json_object_new_string(group_name(s->group)));
        if (s->activation_curve >= 0)
            json_object_object_add(ex, "msyn_activation",
                                   json_object_new_string(m->curve_name[s->activation_curve]));
        json_object_object_add(bn, "extras", ex);
        json_object_array_add(nodes, bn);
        json_object_object_add(sn, "name", json_object_new_string(s->name));
        json_object_object_add(sn, "mesh", json_object_new_int(b));
        json_object_object_add(sn, "translation", vec(s->offset, 3));
        const double *oq = s->offset_quat;
        if (oq[0] || oq[1] || oq[2] || oq[3]) {
            unit_quat_xyzw(oq, qf);
            double od[4] = {qf[0], qf[1], qf[2], qf[3]};
            json_object_object_add(sn, "rotation", vec(od, 4));
        }
        json_object_array_add(nodes, sn);
        for (int k = 0; k < ns; k++)
            for (int c = 0; c < 3; c++)
                buf[3 * k + c] = (float)m->pos[((size_t)k * (size_t)nb + (size_t)b) * 3 + (size_t)c];
        int out_t = add_floats(g, buf, ns, 3, 0, 0);
        add_channel(samplers, channels, input, out_t, body_node, "translation");
        for (int k = 0; k < ns; k++)
            unit_quat_xyzw(m->quat + ((size_t)k * (size_t)nb + (size_t)b) * 4, buf + 4 * k);
        int out_r = add_floats(g, buf, ns, 4, 0, 0);
        add_channel(samplers, channels, input, out_r, body_node, "rotation");
    }
    json_object *anim = json_object_new_object(), *anims = json_object_new_array();
    json_object_object_add(anim, "name", json_object_new_string("run"));
    json_object_object_add(anim, "samplers", samplers);
    json_object_object_add(anim, "channels", channels);
    json_object_array_add(anims, anim);
    json_object_object_add(doc, "animations", anims);

    // Curves and the scene.
    json_object *curves = json_object_new_array(), *flex = json_object_new_array();
    for (int c = 0; c < m->n_curves && !rc; c++) {
        for (int k = 0; k < ns; k++)
            buf[k] = (float)m->curve[(size_t)k * (size_t)m->n_curves + (size_t)c];
        json_object *co = json_object_new_object();
        json_object_object_add(co, "name", json_object_new_string(m->curve_name[c]));
        json_object_object_add(co, "accessor", json_object_new_int(add_floats(g, buf, ns, 1, 0, 1)));
        json_object_array_add(curves, co);
        if (c < m->n_flexion)
            json_object_array_add(flex, json_object_new_string(m->curve_name[c]));
    }
    free(buf);
    json_object *msyn = json_object_new_object(), *sx = json_object_new_object(),
                *scene = json_object_new_object(), *scenes = json_object_new_array(),
                *sn = json_object_new_array();
    json_object_object_add(msyn, "time_accessor", json_object_new_int(input));
    json_object_object_add(msyn, "time_start_s", json_object_new_double(m->time[0]));
    json_object_object_add(msyn, "curves", curves);
    json_object_object_add(msyn, "flexion", flex);
    json_object_object_add(msyn, "ball", json_object_new_int(m->ball >= 0 ? 1 + 2 * m->ball : -1));
    json_object_object_add(sx, "msyn", msyn);
    json_object_array_add(sn, json_object_new_int(0));
    json_object_object_add(scene, "name", json_object_new_string("run"));
    json_object_object_add(scene, "nodes", sn);
    json_object_object_add(scene, "extras", sx);
    json_object_array_add(scenes, scene);
    json_object_object_add(doc, "scenes", scenes);
    json_object_object_add(doc, "scene", json_object_new_int(0));
    return rc ? rc : g->failed ? MSYN_ENOMEM : 0;
}

static void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16),
    p[3] = (unsigned char)(v >> 24);
}

int msyn_gltf_encode(const msyn_gltf_motion *m, unsigned char **out, size_t *len, char *err,
                     size_t err_len)
{
    int rc = msyn_gltf_check(m, err, err_len);
    if (rc)
        return rc;
    glb g = {.views = json_object_new_array(), .accessors = json_object_new_array()};
    json_object *doc = json_object_new_object(), *asset = json_object_new_object();
    json_object_object_add(asset, "version", json_object_new_string("2.0"));
    json_object_object_add(asset, "generator", json_object_new_string("msyn"));
    json_object_object_add(doc, "asset", asset);
    rc = build(&g, m, doc);
    json_object_object_add(doc, "bufferViews", g.views);
    json_object_object_add(doc, "accessors", g.accessors);
    json_object *buffers = json_object_new_array(), *b0 = json_object_new_object();
    json_object_object_add(b0, "byteLength", json_object_new_int64((int64_t)g.len));
    json_object_array_add(buffers, b0);
    json_object_object_add(doc, "buffers", buffers);
    if (!rc) {
        const char *js = json_object_to_json_string_ext(doc, JSON_C_TO_STRING_PLAIN |
                                                                 JSON_C_TO_STRING_NOSLASHESCAPE);
        size_t jl = strlen(js), jpad = (jl + 3) & ~(size_t)3;
        size_t total = 12 + 8 + jpad + 8 + g.len;
        unsigned char *o = malloc(total);
        if (!o || total > UINT32_MAX) {
            free(o);
            rc = msyn_fail(err, err_len, MSYN_ENOMEM, "gltf: out of memory for %zu bytes", total);
        } else {
            put_u32(o, 0x46546C67u); // "glTF"
            put_u32(o + 4, 2);
            put_u32(o + 8, (uint32_t)total);
            put_u32(o + 12, (uint32_t)jpad);
            put_u32(o + 16, 0x4E4F534Au); // "JSON"
            memcpy(o + 20, js, jl);
            memset(o + 20 + jl, ' ', jpad - jl);
            put_u32(o + 20 + jpad, (uint32_t)g.len);
            put_u32(o + 24 + jpad, 0x004E4942u); // "BIN\0"
            memcpy(o + 28 + jpad, g.bin, g.len);
            *out = o, *len = total;
        }
    } else if (rc == MSYN_ENOMEM) {
        msyn_fail(err, err_len, rc, "gltf: out of memory");
    }
    json_object_put(doc);
    free(g.bin);
    return rc;
}

int msyn_gltf_write(const msyn_gltf_motion *m, const char *path, char *err, size_t err_len)
{
    unsigned char *bytes = NULL;
    size_t len = 0;
    int rc = msyn_gltf_encode(m, &bytes, &len, err, err_len);
    if (rc)
        return rc;
    msyn_atomic_file f;
    rc = msyn_atomic_open(&f, path, err, err_len);
    if (!rc) {
        if (fwrite(bytes, 1, len, f.fp) != len) {
            msyn_atomic_abort(&f);
            rc = msyn_fail(err, err_len, MSYN_EIO, "%s: write failed", path);
        } else {
            rc = msyn_atomic_commit(&f, err, err_len);
        }
    }
    free(bytes);
    return rc;
}

// --- bodies -----------------------------------------------------------------

msyn_gltf_body msyn_gltf_default_body(const char *name, msyn_gltf_shape shape, double s0, double s1,
                                      double s2)
{
    msyn_gltf_body b;
    memset(&b, 0, sizeof b);
    snprintf(b.name, sizeof b.name, "%s", name ? name : "");
    b.shape = shape;
    b.size[0] = s0, b.size[1] = s1, b.size[2] = s2;
    b.offset_quat[0] = 1;
    b.color[0] = b.color[1] = b.color[2] = 0.7, b.color[3] = 1;
    b.group = MSYN_GLTF_SIMULATED;
    b.activation_curve = -1;
    return b;
}

msyn_gltf_body msyn_gltf_body_from_spec(const msyn_body_spec *s)
{
    double len = sqrt(s->seg[0] * s->seg[0] + s->seg[1] * s->seg[1] + s->seg[2] * s->seg[2]);
    msyn_gltf_body b = s->geom == MSYN_GEOM_BOX
                           ? msyn_gltf_default_body(s->name, MSYN_GLTF_BOX, s->box[0], s->box[1], s->box[2])
                           : msyn_gltf_default_body(s->name, MSYN_GLTF_CAPSULE, s->radius,
                                                    len - 2 * s->radius > 1e-3 ? len - 2 * s->radius : 1e-3,
                                                    0);
    for (int k = 0; k < 3; k++)
        b.offset[k] = s->joint_pos[k] + 0.5 * s->seg[k] - s->com[k];
    if (s->geom != MSYN_GEOM_BOX && len > 0) { // local z onto seg, as skeleton.c
        double z[3] = {s->seg[0] / len, s->seg[1] / len, s->seg[2] / len}, r[9];
        msyn_rot_z_onto(z, r);
        msyn_rot_to_quat(r, b.offset_quat);
    }
    return b;
}

int msyn_gltf_body_from_geom(dGeomID g, const char *name, msyn_gltf_body *out, char *err,
                             size_t err_len)
{
    int cls = dGeomGetClass(g);
    dReal r, l;
    dVector3 side;
    switch (cls) {
    case dCapsuleClass:
        dGeomCapsuleGetParams(g, &r, &l);
        *out = msyn_gltf_default_body(name, MSYN_GLTF_CAPSULE, r, l, 0);
        break;
    case dCylinderClass:
        dGeomCylinderGetParams(g, &r, &l);
        *out = msyn_gltf_default_body(name, MSYN_GLTF_CYLINDER, r, l, 0);
        break;
    case dBoxClass:
        dGeomBoxGetLengths(g, side);
        *out = msyn_gltf_default_body(name, MSYN_GLTF_BOX, side[0], side[1], side[2]);
        break;
    case dSphereClass:
        *out = msyn_gltf_default_body(name, MSYN_GLTF_SPHERE, dGeomSphereGetRadius(g), 0, 0);
        break;
    default:
        return msyn_fail(err, err_len, MSYN_EINVAL, "gltf: geom %s: class %d has no mesh", name, cls);
    }
    if (dGeomGetBody(g)) {
        const dReal *p = dGeomGetOffsetPosition(g);
        dQuaternion q;
        dGeomGetOffsetQuaternion(g, q);
        for (int k = 0; k < 3; k++)
            out->offset[k] = p[k];
        for (int k = 0; k < 4; k++)
            out->offset_quat[k] = q[k];
    }
    return 0;
}

void msyn_gltf_sample_bodies(const dBodyID *bodies, int n, double *pos, double *quat)
{
    for (int i = 0; i < n; i++) {
        const dReal *p = dBodyGetPosition(bodies[i]), *q = dBodyGetQuaternion(bodies[i]);
        for (int k = 0; k < 3; k++)
            pos[3 * i + k] = p[k];
        for (int k = 0; k < 4; k++)
            quat[4 * i + k] = q[k];
    }
}
