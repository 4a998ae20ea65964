// Shared pieces of the libFuzzer harnesses: the loaders read files by path,
// so each input is written to a per-process temporary file first.
#ifndef MSYN_FUZZ_H
#define MSYN_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/// Path of this process's temporary file number k (0..3), under /tmp.
static inline const char *fuzz_path(int k, const char *ext)
{
    static char buf[4][96];
    snprintf(buf[k], sizeof buf[k], "/tmp/msyn_fuzz_%ld_%d%s", (long)getpid(), k, ext);
    return buf[k];
}

/// Write size bytes to fuzz_path(k, ext) and return the path; aborts the run on failure.
static inline const char *fuzz_file(int k, const char *ext, const uint8_t *data, size_t size)
{
    const char *p = fuzz_path(k, ext);
    FILE *fp = fopen(p, "wb");
    if (!fp || (size && fwrite(data, 1, size, fp) != size) || fclose(fp)) {
        perror(p);
        abort();
    }
    return p;
}

/// A fuzzer-detected failure of a property the loader promises (not a sanitizer report).
#define FUZZ_CHECK(cond)                                                                      \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            fprintf(stderr, "%s:%d: property failed: %s\n", __FILE__, __LINE__, #cond);       \
            abort();                                                                          \
        }                                                                                     \
    } while (0)

#endif
