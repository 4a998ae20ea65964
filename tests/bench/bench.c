// make bench: runs every group, prints a table, writes --json FILE.
#include "bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

enum { MAX_FIGURES = 64 };
static struct {
    char name[64], unit[16], target[64];
    double value;
} figures[MAX_FIGURES];
static int n_figures;

double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_median(double (*fn)(void *), void *arg, int runs)
{
    double v[64];
    if (runs < 5) // issue 7: never fewer than 5 timed runs
        runs = 5;
    if (runs > 64)
        runs = 64;
    fn(arg); // warm-up
    for (int i = 0; i < runs; i++)
        v[i] = fn(arg);
    qsort(v, (size_t)runs, sizeof v[0], cmp);
    return runs % 2 ? v[runs / 2] : 0.5 * (v[runs / 2 - 1] + v[runs / 2]);
}

void bench_report(const char *name, double value, const char *unit, const char *target)
{
    if (n_figures == MAX_FIGURES)
        return;
    snprintf(figures[n_figures].name, sizeof figures[0].name, "%s", name);
    snprintf(figures[n_figures].unit, sizeof figures[0].unit, "%s", unit);
    snprintf(figures[n_figures].target, sizeof figures[0].target, "%s", target ? target : "");
    figures[n_figures++].value = value;
    printf("%-28s %14.4g %-6s %s\n", name, value, unit, target ? target : "");
    fflush(stdout);
}

// A JSON string literal (quotes, backslashes and control characters escaped).
static void json_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(fp, "\\%c", c);
        else if (c < 0x20)
            fprintf(fp, "\\u%04x", c);
        else
            fputc(c, fp);
    }
    fputc('"', fp);
}

static const char *compiler(void)
{
#if defined(__clang__)
    return "clang " __clang_version__;
#elif defined(__GNUC__)
    return "gcc " __VERSION__;
#else
    return "unknown";
#endif
}

int main(int argc, char **argv)
{
    const char *json = NULL, *cflags = "", *only = NULL;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--json"))
            json = argv[i + 1];
        else if (!strcmp(argv[i], "--cflags"))
            cflags = argv[i + 1];
        else if (!strcmp(argv[i], "--only")) // one group, e.g. --only batch
            only = argv[i + 1];
    }
    static const struct {
        const char *name;
        void (*fn)(void);
    } groups[] = {{"muscle", bench_muscle}, {"synergy", bench_synergy},
                  {"skeleton", bench_skeleton}, {"pipeline", bench_pipeline},
                  {"throw", bench_throw}, {"character", bench_character},
                  {"batch", bench_batch}, {"gltf", bench_gltf},
                  {"atlas", bench_atlas}};
    printf("%-28s %14s %-6s %s\n", "figure", "median", "unit", "target");
    for (size_t g = 0; g < sizeof groups / sizeof groups[0]; g++)
        if (!only || !strcmp(only, groups[g].name))
            groups[g].fn();
    if (json) {
        // Written beside the final name, then renamed: a reader never sees half a file.
        char tmp[4096];
        snprintf(tmp, sizeof tmp, "%s.tmp%ld", json, (long)getpid());
        FILE *fp = fopen(tmp, "w");
        if (!fp) {
            perror(tmp);
            return 1;
        }
        fprintf(fp, "{\n  \"cores\": %ld,\n  \"compiler\": ", sysconf(_SC_NPROCESSORS_ONLN));
        json_string(fp, compiler());
        fprintf(fp, ",\n  \"cflags\": ");
        json_string(fp, cflags);
        for (int i = 0; i < n_figures; i++) {
            fprintf(fp, ",\n  ");
            json_string(fp, figures[i].name);
            if (isfinite(figures[i].value))
                fprintf(fp, ": %.6g", figures[i].value);
            else
                fprintf(fp, ": null"); // JSON has no NaN or Inf
        }
        fprintf(fp, "\n}\n");
        if (ferror(fp) | (fclose(fp) != 0) || rename(tmp, json) != 0) {
            perror(json);
            remove(tmp);
            return 1;
        }
        printf("wrote %s\n", json);
    }
    return 0;
}
