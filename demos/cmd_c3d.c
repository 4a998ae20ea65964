// msyn c3d: what a C3D file holds (--list), its 3-D points and analog
// channels as CSV tables (core/c3d.h).
#include "c3d.h"
#include "cli.h"
#include "csv_table.h"
#include "errors.h"

#include <ctype.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp, "usage: msyn c3d FILE.c3d [--markers MARKERS.csv] [--analog ANALOG.csv] [--list]\n\n"
                "Reads a C3D file (Intel, DEC or MIPS; integer or float storage) and\n"
                "  --list          prints its processor, frames, rates, point labels (with\n"
                "                  their invalid-sample counts), analog channels and events\n"
                "                  (the default when no output is asked)\n"
                "  --markers FILE  writes time_s,<label>_x,<label>_y,<label>_z per frame, in the\n"
                "                  file's POINT:UNITS; invalid samples are written as nan\n"
                "  --analog FILE   writes time_s,<label>... per analog sample, scaled\n"
                "                  ((raw - OFFSET) * SCALE * GEN_SCALE)\n"
                "Labels: characters outside [A-Za-z0-9_] become '_'. Exit 0 ok, 1 internal\n"
                "error, 2 bad input (the message names the byte offset or parameter).\n");
}

// A label as a CSV column name: [A-Za-z0-9_] kept, everything else '_'.
static void column_name(char *out, size_t cap, const char *label, const char *suffix)
{
    size_t k = 0;
    for (; label[k] && k + 1 < cap; k++)
        out[k] = isalnum((unsigned char)label[k]) || label[k] == '_' ? label[k] : '_';
    out[k] = '\0';
    snprintf(out + k, cap - k, "%s", suffix);
}

// The markers (kind 0) or analog channels (kind 1) as a table with a time column.
static int fill_table(const msyn_c3d *c, int kind, msyn_table *t)
{
    int per = kind ? 1 : 3, nch = kind ? c->n_analog : c->n_points;
    int rows = kind ? c->n_frames * c->analog_per_frame : c->n_frames, cols = 1 + per * nch;
    char(*nm)[MSYN_C3D_LABEL + 4] = calloc((size_t)cols, sizeof *nm);
    const char **names = calloc((size_t)cols, sizeof *names);
    int rc = !nm || !names;
    if (!rc) {
        static const char *const axis[3] = {"_x", "_y", "_z"};
        names[0] = "time_s";
        for (int i = 0; i < nch; i++)
            for (int k = 0; k < per; k++) {
                column_name(nm[1 + per * i + k], sizeof nm[0],
                            kind ? c->analog_label[i] : c->point_label[i], kind ? "" : axis[k]);
                names[1 + per * i + k] = nm[1 + per * i + k];
            }
        rc = msyn_table_init(t, rows, cols, names, NULL, NULL);
    }
    free(nm), free(names);
    if (rc)
        return MSYN_ENOMEM;
    double rate = kind ? c->analog_rate : c->point_rate;
    const double *src = kind ? c->analog : c->points;
    for (int r = 0; r < rows; r++) {
        t->data[(size_t)r * cols] = r / rate;
        memcpy(&t->data[(size_t)r * cols + 1], src + (size_t)r * (cols - 1),
               sizeof(double) * (cols - 1));
    }
    return 0;
}

static void list(const char *path, const msyn_c3d *c)
{
    static const char *const proc[] = {"", "Intel", "DEC", "MIPS"};
    printf("%s: %s, %s storage, %d frames from frame %d at %g Hz, %d points (%s), %d analog channels "
           "at %g Hz (%d per frame), %d events\n",
           path, proc[c->processor], c->float_storage ? "float" : "integer", c->n_frames, c->first_frame,
           c->point_rate, c->n_points, c->point_units, c->n_analog, c->analog_rate, c->analog_per_frame,
           c->n_events);
    for (int p = 0; p < c->n_points; p++) {
        int missing = 0;
        for (int f = 0; f < c->n_frames; f++)
            missing += c->residual[(size_t)f * c->n_points + p] < 0;
        printf("point  %3d %-32s %d invalid\n", p + 1, c->point_label[p], missing);
    }
    for (int a = 0; a < c->n_analog; a++)
        printf("analog %3d %-32s %s\n", a + 1, c->analog_label[a], c->analog_units[a]);
    for (int e = 0; e < c->n_events; e++)
        printf("event  %3d %-32s %-8s %.4f s\n", e + 1, c->event[e].label, c->event[e].context,
               c->event[e].time);
}

// Build both tables first, then write them: a failure leaves no half output.
static int write_tables(const msyn_c3d *c, const char *markers, const char *analog)
{
    msyn_table t[2] = {{0}, {0}};
    const char *out[2] = {markers, analog};
    char err[512];
    int status = MSYN_EXIT_OK;
    for (int k = 0; k < 2 && status == MSYN_EXIT_OK; k++)
        if (out[k] && fill_table(c, k, &t[k]))
            fprintf(stderr, "msyn c3d: out of memory\n"), status = MSYN_EXIT_INTERNAL;
    for (int k = 0; k < 2 && status == MSYN_EXIT_OK; k++)
        if (out[k] && msyn_table_write(out[k], &t[k], 9, err, sizeof err)) {
            fprintf(stderr, "msyn c3d: %s\n", err);
            status = MSYN_EXIT_BAD_INPUT;
        } else if (out[k]) {
            printf("wrote %s (%d rows)\n", out[k], t[k].n_rows);
        }
    msyn_table_free(&t[0]), msyn_table_free(&t[1]);
    return status;
}

int msyn_cmd_c3d(int argc, char **argv)
{
    static const struct option opts[] = {{"markers", required_argument, 0, 'm'},
                                         {"analog", required_argument, 0, 'a'},
                                         {"list", no_argument, 0, 'l'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *markers = NULL, *analog = NULL, *in = NULL;
    int do_list = 0;
    optind = 1;
    for (int ch; (ch = getopt_long(argc, argv, "m:a:lh", opts, NULL)) != -1;) {
        if (ch == 'm')
            markers = optarg;
        else if (ch == 'a')
            analog = optarg;
        else if (ch == 'l')
            do_list = 1;
        else if (ch == 'h')
            return help(stdout), MSYN_EXIT_OK;
        else
            return help(stderr), MSYN_EXIT_BAD_INPUT;
    }
    if (optind < argc)
        in = argv[optind++];
    if (!in || optind < argc) {
        fprintf(stderr, "msyn c3d: %s\n", !in ? "missing FILE.c3d" : "unexpected argument");
        return help(stderr), MSYN_EXIT_BAD_INPUT;
    }
    char err[512];
    msyn_c3d c;
    int rc = msyn_c3d_read(in, &c, err, sizeof err);
    if (rc) {
        fprintf(stderr, "msyn c3d: %s\n", err);
        return rc == MSYN_ENOMEM ? MSYN_EXIT_INTERNAL : MSYN_EXIT_BAD_INPUT;
    }
    if (analog && c.n_analog == 0) {
        fprintf(stderr, "msyn c3d: %s: --analog: the file has no analog channels (ANALOG:USED 0)\n", in);
        msyn_c3d_free(&c);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (do_list || (!markers && !analog))
        list(in, &c);
    int status = write_tables(&c, markers, analog);
    msyn_c3d_free(&c);
    return status;
}
