// The atlas's shared pieces (internal: the cell fit and the plan's refinement).
#ifndef MSYN_THROW_ATLAS_INTERNAL_H
#define MSYN_THROW_ATLAS_INTERNAL_H

#include "throw_atlas.h"

/// Monotonic wall time (s).
double msyn_atlas_now(void);
/// Where a ball let go at p (centre) with velocity v lands with its underside
/// at height h (ODE's discrete free flight); 0 with L, or 1 if it never gets
/// there on its way down.
int msyn_atlas_land_at(double h, double radius, double g, double dt, const double *p,
                       const double *v, double L[3]);

/// A release picked among held rows.
typedef struct msyn_release_pick {
    int row;
    double cost, error, L[3];
} msyn_release_pick;

/// The held rows' best release for distance d (from the spawn point) at height
/// h, rows between lo_t and hi_t going upward or level: least (e / ls)^2 +
/// w_release ((t - release_ref) / release_scale)^2. row -1: none lands.
msyn_release_pick msyn_atlas_pick_release(const msyn_throw_atlas *a, const double *rows,
                                          int n_rows, double d, double h, double lo_t,
                                          double hi_t, double ls, double w_release,
                                          double release_scale, double release_ref);

/// msyn_throw_atlas_interpolate without the midway correction.
int msyn_throw_atlas_interpolate_raw(const msyn_throw_atlas *a, double d, double h,
                                     msyn_throw_shape *sh, double *bearing, double *dist_error,
                                     int *reachable);

#endif
