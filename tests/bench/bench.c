// make bench: runs every group, prints a table, writes --json FILE.
#include "bench.h"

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

int main(int argc, char **argv)
{
    const char *json = NULL, *cflags = "";
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--json"))
            json = argv[i + 1];
        else if (!strcmp(argv[i], "--cflags"))
            cflags = argv[i + 1];
    }
    printf("%-28s %14s %-6s %s\n", "figure", "median", "unit", "target");
    bench_muscle();
    bench_synergy();
    bench_skeleton();
    if (json) {
        FILE *fp = fopen(json, "w");
        if (!fp) {
            perror(json);
            return 1;
        }
        fprintf(fp, "{\n  \"cores\": %ld,\n  \"cflags\": \"%s\"", sysconf(_SC_NPROCESSORS_ONLN), cflags);
        for (int i = 0; i < n_figures; i++)
            fprintf(fp, ",\n  \"%s\": %.6g", figures[i].name, figures[i].value);
        fprintf(fp, "\n}\n");
        fclose(fp);
        printf("wrote %s\n", json);
    }
    return 0;
}
