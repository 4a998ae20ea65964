// Numeric CSV tables with one header line: the trajectory, EMG, activation
// and synergy files of the design. Loaders name file, line and column on error.
#ifndef MSYN_CSV_TABLE_H
#define MSYN_CSV_TABLE_H

#include <stddef.h>

/// A table of n_rows x n_cols finite numbers, row-major, with column names.
/// With labels (first column text, e.g. W.csv's muscle names) row_label[i] is set
/// and the numeric columns start after it (names[0] is the label column's header).
typedef struct msyn_table {
    int n_rows, n_cols;  ///< numeric columns only
    char **names;        ///< n_cols numeric column names
    char *label_header;  ///< header of the label column, or NULL
    char **row_label;    ///< n_rows labels, or NULL
    double *data;        ///< data[r * n_cols + c]
    int *row_line;       ///< file line of each row (read tables only), or NULL
} msyn_table;

/// Read path; with_labels: first column is text. 0 or MSYN_EIO/MSYN_EPARSE with
/// "FILE:LINE:COL: ..." in err. Every cell must be a finite number.
int msyn_table_read(const char *path, int with_labels, msyn_table *t, char *err, size_t err_len);
/// Check that column 0 is named time_s, strictly increasing, with at least min_rows rows.
int msyn_table_check_time(const msyn_table *t, const char *path, int min_rows, char *err,
                          size_t err_len);
/// Check every value of columns first_col.. is >= min; else "FILE:LINE:COL (name): ..." and MSYN_EPARSE.
int msyn_table_check_min(const msyn_table *t, const char *path, int first_col, double min,
                         char *err, size_t err_len);
/// File line of data row `row` (row + 2 for tables not read from a file).
int msyn_table_line(const msyn_table *t, int row);
/// Index of the column with this name, or -1.
int msyn_table_column(const msyn_table *t, const char *name);
/// A zeroed table of the given shape with copies of the names (labels: NULL for none).
int msyn_table_init(msyn_table *t, int n_rows, int n_cols, const char *const *names,
                    const char *label_header, const char *const *row_labels);
/// Write with "%.*g" (digits significant) through a temporary file and rename.
int msyn_table_write(const char *path, const msyn_table *t, int digits, char *err, size_t err_len);
/// Free everything the table owns and zero it.
void msyn_table_free(msyn_table *t);

#endif
