#include "json_file.h"
#include "atomic_write.h"

#include <json.h>
#include <stdio.h>

int msyn_json_write_file(const char *path, struct json_object *o, char *err, size_t n)
{
    msyn_atomic_file f;
    int rc = msyn_atomic_open(&f, path, err, n);
    if (rc)
        return rc;
    fprintf(f.fp, "%s\n", json_object_to_json_string_ext(o, JSON_C_TO_STRING_PRETTY |
                                                              JSON_C_TO_STRING_SPACED |
                                                              JSON_C_TO_STRING_NOSLASHESCAPE));
    return msyn_atomic_commit(&f, err, n);
}
