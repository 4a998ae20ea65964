// libFuzzer: BVH motion files through msyn_bvh_parse (from memory) and
// msyn_bvh_read (from a file); what parses is walked by forward kinematics.
#include "bvh.h"
#include "errors.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    FUZZ_CHECK(text != NULL);
    memcpy(text, data, size);
    text[size] = '\0';
    char err[512];
    msyn_bvh b;
    int rc = msyn_bvh_parse(text, "fuzz.bvh", &b, err, sizeof err);
    free(text);
    FUZZ_CHECK(rc == 0 || rc == MSYN_EPARSE || rc == MSYN_ENOMEM);
    if (rc == 0) {
        FUZZ_CHECK(b.n_joints >= 1 && b.n_channels >= 1 && b.n_frames >= 1 && b.frame_time > 0);
        int sum = 0;
        for (int j = 0; j < b.n_joints; j++) {
            const msyn_bvh_joint *jt = &b.joint[j];
            FUZZ_CHECK(jt->parent < j && (j == 0) == (jt->parent < 0));
            FUZZ_CHECK(jt->n_channels >= 0 && jt->n_channels <= MSYN_BVH_MAX_CHANNELS);
            FUZZ_CHECK(jt->first_channel == sum);
            sum += jt->n_channels;
            FUZZ_CHECK(msyn_bvh_find(&b, jt->name) >= 0);
        }
        FUZZ_CHECK(sum == b.n_channels);
        double *pos = malloc(sizeof(double) * 3 * (size_t)b.n_joints);
        double *rot = malloc(sizeof(double) * 9 * (size_t)b.n_joints);
        double *end = malloc(sizeof(double) * 3 * (size_t)b.n_joints);
        FUZZ_CHECK(pos && rot && end);
        msyn_bvh_fk(&b, 0, pos, rot, end);
        msyn_bvh_fk(&b, b.n_frames - 1, pos, rot, NULL);
        free(pos), free(rot), free(end);
    }
    // The file path: the same answer, unless the input holds a NUL byte (refused).
    const char *p = fuzz_file(0, ".bvh", data, size);
    msyn_bvh f;
    int rf = msyn_bvh_read(p, &f, err, sizeof err);
    remove(p);
    if (!memchr(data, 0, size))
        FUZZ_CHECK((rf == 0) == (rc == 0) && f.n_frames == b.n_frames && f.n_channels == b.n_channels);
    else
        FUZZ_CHECK(rf == MSYN_EPARSE);
    msyn_bvh_free(&f);
    msyn_bvh_free(&b);
    return 0;
}
