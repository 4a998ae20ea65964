// Where the bundled data lives: models/data in the source tree, PREFIX/share/msyn
// after `make install`. A name relative to that folder ("twin/target.csv",
// "cmu/124_01.bvh") is looked up, first hit wins, in
//   1. $MSYN_DATA (a folder), if set;
//   2. models/data under the current directory (running from the source tree);
//   3. ../models/data and ../share/msyn beside the running executable's folder
//      (build/msyn in the source tree; PREFIX/bin/msyn after install, wherever
//      PREFIX is);
//   4. MSYN_DATADIR, the install folder the library was built for.
#ifndef MSYN_DATA_PATH_H
#define MSYN_DATA_PATH_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// The path of bundled data file rel in out[0..n); 0, or MSYN_EIO with a
/// message naming rel and every folder tried (MSYN_EINVAL if out is too small).
int msyn_data_path(const char *rel, char *out, size_t n, char *err, size_t err_len);

MSYN_END_DECLS

#endif
