// Shared pieces of the msyn command line: subcommand signature, exit codes,
// number parsing for option values, output directories.
#ifndef MSYN_CLI_H
#define MSYN_CLI_H

#include <stddef.h>

/// Exit statuses of every subcommand.
enum { MSYN_EXIT_OK = 0, MSYN_EXIT_INTERNAL = 1, MSYN_EXIT_BAD_INPUT = 2 };

/// One subcommand: argv[0] is its name; returns an exit status.
typedef int (*msyn_command_fn)(int argc, char **argv);

int msyn_cmd_demo(int argc, char **argv);
int msyn_cmd_bvh(int argc, char **argv);
int msyn_cmd_c3d(int argc, char **argv);
int msyn_cmd_angles(int argc, char **argv);
int msyn_cmd_replay(int argc, char **argv);
int msyn_cmd_extract(int argc, char **argv);
int msyn_cmd_simulate(int argc, char **argv);
int msyn_cmd_twin(int argc, char **argv);
int msyn_cmd_pipeline(int argc, char **argv);
int msyn_cmd_scene(int argc, char **argv);
int msyn_cmd_throw(int argc, char **argv);
int msyn_cmd_export(int argc, char **argv);
int msyn_cmd_view(int argc, char **argv);
int msyn_cmd_atlas(int argc, char **argv);
int msyn_cmd_batch(int argc, char **argv);

/// Parse a finite double option value; on error print "msyn NAME: --OPT: ..." and return -1.
int msyn_cli_double(const char *cmd, const char *opt, const char *text, double *out);
/// Parse exactly n comma-separated finite doubles ("1.5,4.2"); as above.
int msyn_cli_doubles(const char *cmd, const char *opt, const char *text, int n, double *out);
/// Parse an integer option value within [lo, hi]; as above.
int msyn_cli_int(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out);
/// mkdir -p; 0 or -1 with a message naming the directory.
int msyn_cli_mkdir(const char *cmd, const char *dir);
/// If *path is NULL, point it at bundled data file rel (core/data_path.h),
/// resolved into buf; 0, or MSYN_EXIT_BAD_INPUT with "msyn CMD: ..." printed.
int msyn_cli_bundled(const char *cmd, const char **path, const char *rel, char *buf, size_t n);
/// Join dir and name into buf (size n).
const char *msyn_cli_path(char *buf, size_t n, const char *dir, const char *name);

#endif
