// JSON reports and data files written whole: pretty-printed through a
// temporary file, then renamed (json-c objects).
#ifndef MSYN_JSON_FILE_H
#define MSYN_JSON_FILE_H

#include <stddef.h>

struct json_object;

/// Write o to path (pretty, "/" unescaped, trailing newline); 0 or MSYN_EIO with a message.
int msyn_json_write_file(const char *path, struct json_object *o, char *err, size_t err_len);

#endif
