// A throw atlas: throws fitted offline over a grid of targets, planned at run
// time without simulation.
//
// A target is a point. The character turns to face it (its whole recorded
// motion rotated about the up axis at the spawn point, kinematically), so the
// muscles solve two numbers: the horizontal distance d from the spawn point
// and the height h above the feet. A throw lands where the ball's underside
// crosses height h on its way down (a platform's top; the ground for h = 0).
//
// Each cell's throw keeps the recorded human's C(t): every synergy's recorded
// c0_j(t) scaled by a gain, shifted in time and, for all synergies together,
// slowed down or sped up about the recorded release (msyn_skel_throw_change's
// gain, shift, pace; capped at 1), so bell shapes stay bell shapes; the
// release time is solved, not searched (msyn_skel_throw_hold: the held ball's
// state after every step, each step's release predicted as free flight),
// among releases going upward or level only. A cell's fit (BOBYQA over the
// 2N + 1 numbers) starts from its fitted neighbour (continuation along d).
// Where no such throw reaches within reach_radius, the burst fallback: C(t)
// made anew of two full-drive bursts per synergy (msyn_skel_throw_change's
// bursts), BOBYQA over their onsets and lengths from the start's bursts (or
// the smooth best's runs above 0.5), the release solved alike within a wider
// window; the cell keeps whichever lands nearer, its family recorded
// (shape.bursts). A cell started from a burst cell is fitted with bursts only
// (continuation keeps the family). Cells neither family reaches are marked
// unreachable with their best error.
//
// The build then throws the plan interpolated halfway between neighbouring
// reachable cells and stores how far it lands beyond its target; the plan
// asks the interpolation for the distance d - delta, delta those midway
// errors interpolated with the bump 4 u (1 - u) (0 at the cells, 1 halfway):
// the curvature bilinear interpolation misses, corrected to first order.
//
// The plan interpolates bilinearly in (d, h) over the reachable corners of the
// grid cell holding the target that are of one family, the family of the
// reachable corner weighing most (weights of the other corners dropped, the
// rest renormalised; outside the grid or with no reachable corner, the nearest
// reachable cell): two families are never blended; the grid is regular and the fitted numbers vary smoothly
// along it (continuation), so bilinear interpolation is exact at the cells,
// continuous between them and O(1) with no search; natural-neighbour
// interpolation gives the same weights on a regular grid at a higher cost. An
// optional refinement (a rollout budget and a wall-clock budget) replays the
// plan held, solves its release again, and takes secant steps on the distance
// it asks the atlas for until the predicted landing is within tolerance.
//
// Re-entrant: no state outside the objects. msyn_throw_atlas_build fits the
// first row (h0) along d (continuation outwards from the recorded throw's
// distance, each cell from the last reachable one before it), and every
// higher cell from the cell below it (continuation upwards: neighbours keep
// one kind of throw). It runs one pool job per cell, in wavefronts (column p
// of the sweep and row h on wavefront p + h), each waiting (inside the
// build's own context) until the one cell it starts from is done; so the
// columns overlap and every cell starts from what a serial sweep gives it. One throw object
// and ODE world per pool worker, a rollout's result independent of what the
// object threw before, so the atlas is bitwise the same for any thread count.
#ifndef MSYN_THROW_ATLAS_H
#define MSYN_THROW_ATLAS_H

#include <stddef.h>

#include "export.h"
#include "skel_throw.h"

MSYN_BEGIN_DECLS

#define MSYN_ATLAS_FORMAT "msyn-throw-atlas"
enum { MSYN_ATLAS_VERSION = 2, MSYN_ATLAS_MAX_CELLS = 10000 };
/// s: the ramps of a burst cell's bursts (msyn_skel_throw_change.burst_ramp)
#define MSYN_ATLAS_BURST_RAMP 0.01

/// A throw's compact numbers, of one of two families. Smooth (bursts 0):
/// c_j(t) = min(1, max(0, gain_j c0_j(pivot + (t - pivot - shift_j) / pace))),
/// pivot the recorded release. Bursts (bursts 1, only where no smooth throw
/// reaches): c_j(t) = the larger of two full-drive bursts [on, on + len]
/// (ramps MSYN_ATLAS_BURST_RAMP), as msyn_skel_throw_change's bursts; gain,
/// shift and pace unused (1, 0, 1). Either way the ball is let go at release.
typedef struct msyn_throw_shape {
    double gain[MSYN_ST_NMAX];
    double shift[MSYN_ST_NMAX]; ///< s
    double pace;                ///< 1: the recorded pace; < 1 faster
    double release;             ///< s: release_time (the ball leaves at the first step from it)
    int bursts;                 ///< 1: the burst family
    double burst_on[MSYN_ST_NMAX][MSYN_ST_BURSTS], burst_len[MSYN_ST_NMAX][MSYN_ST_BURSTS]; ///< s
} msyn_throw_shape;

/// One cell: the throw fitted for the target d ahead, h up. Positions are in
/// the character's frame (x forward, y left, z up) from the spawn point.
typedef struct msyn_atlas_cell {
    double d, h;                ///< m
    msyn_throw_shape shape;
    int reachable;              ///< error <= the atlas's reach_radius
    int bursts;                 ///< 1: C(t) of bursts (shape.bursts): no smooth throw reached it
    double error;               ///< m: |landing distance - d| (the heading makes up the bearing)
    double landing[3];          ///< where it lands (z = h)
    double bearing;             ///< rad: the landing point's angle about up from forward
    double release_pos[3], release_vel[3];
    double release_speed, release_angle_deg; ///< m/s; degrees above horizontal (>= 0)
    double correlation;         ///< Pearson's r of C(t) with the recorded C(t), all samples and synergies
    /// m: how far the plan interpolated halfway to the next cell in d (in h)
    /// lands beyond its target, thrown as planned (0: no reachable neighbour)
    double mid_d_error, mid_h_error;
    int rollouts;               ///< simulated for the fit
    double seconds;             ///< the fit's wall time (not in the file: it would differ run to run)
} msyn_atlas_cell;

/// An atlas (msyn_throw_atlas_free). cell[ih * nd + id] is (d0 + id dstep, h0 + ih hstep).
typedef struct msyn_throw_atlas {
    int nd, nh;
    double d0, dstep, h0, hstep;
    msyn_atlas_cell *cell;
    int n_syn, n_target;
    double t0, period;          ///< the recorded C(t)'s sample times
    double *C0;                 ///< n_target x n_syn: the recorded C(t)
    double pivot;               ///< s: the recorded release
    double dt;                  ///< the simulation step (s)
    double reach_radius;        ///< m
    double spawn[2];            ///< the spawn point in the throw's skeleton frame (m)
    double ball_radius;         ///< m
    double gravity;             ///< m/s^2 (> 0, down)
    int predictive_stops;       ///< the physics the cells were fitted with
    char model_fp[17], synergy_fp[17]; ///< hex FNV-1a 64 of the model and of W, C0
    double build_seconds;       ///< (not in the file)
} msyn_throw_atlas;

/// Progress from the build's workers (concurrently: the callback must be thread-safe).
typedef void (*msyn_atlas_progress)(void *ctx, int done, int total, const msyn_atlas_cell *c);

/// Settings of the atlas (msyn_default_atlas_options: the values in brackets).
/// A cell's cost is (e / landing_scale)^2 + w_change (N w_gain (mean gain - 1)^2
/// + sum ((gain - mean gain) / gain_spread)^2 + sum (shift / shift_scale)^2 +
/// (ln pace / pace_scale)^2) + w_release ((release - start's) / release_scale)^2
/// (the start's release: the neighbour's, else the recorded one, so releases
/// move smoothly across the grid),
/// e the landing's distance error: one gain on all synergies is cheap (it keeps
/// C(t)'s shape), synergies apart, shifts and pace are not.
typedef struct msyn_atlas_options {
    double d0, d1, dstep;       ///< m [2, 9, 0.5]
    double h0, h1, hstep;       ///< m [0, 2, 0.5]
    int threads;                ///< [1]; <= 0: one per processor
    double reach_radius;        ///< m [0.1]
    double landing_scale;       ///< m [0.01]
    double w_change;            ///< [0.01]
    double w_gain;              ///< [0.1]
    double gain_spread;         ///< [0.2]
    double shift_scale, pace_scale; ///< [0.02 s, 0.05]
    double w_release, release_scale; ///< [10, 0.02 s]
    double gain_max;            ///< gains in [0, gain_max] [3]
    double shift_max;           ///< |shift| <= it (s) [0.15]
    double pace_min, pace_max;  ///< [0.6, 1.4]
    double release_window;      ///< s either side of the recorded release [0.1]
    int evals;                  ///< rollouts per cell at most [160]
    /// The burst fallback, for a cell no smooth throw reaches within
    /// reach_radius: BOBYQA over every burst's onset and length (in [0,
    /// burst_len_max]) from the start's bursts (a smooth start: its C(t)'s
    /// runs at or above 0.5), at most burst_evals rollouts [240; 0: none];
    /// cost as the smooth one's with w_change sum ((x - start's) / burst_scale)^2.
    int burst_evals;
    double burst_scale, burst_len_max; ///< s [0.05, 0.8]
    double burst_release_window; ///< s either side of the recorded release, for bursts [0.3]
    /// A cell whose start is not a burst cell (the first of a burst chain)
    /// first gets a global search (CRS2, seeded) of at most burst_global_evals
    /// rollouts [0: none], population burst_population [200], from which the
    /// local one starts. It reaches every default cell but its chains' bursts
    /// differ too much from cell to cell to interpolate (README), so it is off.
    int burst_global_evals, burst_population;
    double stop_error;          ///< m: the gain-only stage stops below this error [0.003]
    int predictive_stops;       ///< 1: the character's default physics [1]
    msyn_atlas_progress progress;
    void *progress_ctx;
} msyn_atlas_options;

msyn_atlas_options msyn_default_atlas_options(void);

/// Makes a fresh throw object (its own world) for a build job; 0 or a code with a message.
typedef int (*msyn_throw_factory)(void *ctx, msyn_skel_throw *s, char *err, size_t err_len);

/// The model and synergy fingerprints of a prepared throw (hex, 16 digits + NUL).
void msyn_throw_atlas_fingerprints(const msyn_skel_throw *s, char model_fp[17], char synergy_fp[17]);
/// The atlas's header (grid, recorded C(t), fingerprints) from a prepared throw,
/// cells zeroed at their targets; 0, MSYN_EINVAL (bad grid) or MSYN_ENOMEM.
int msyn_throw_atlas_init(msyn_throw_atlas *a, const msyn_skel_throw *s,
                          const msyn_atlas_options *o, char *err, size_t err_len);
void msyn_throw_atlas_free(msyn_throw_atlas *a);
/// Fit one cell (d, h) with throw s (set to the options' physics), starting from
/// start (NULL: the recorded throw); 0 with *c filled (reachable or not), or a code.
int msyn_throw_atlas_fit_cell(msyn_skel_throw *s, const msyn_throw_atlas *a, double d, double h,
                              const msyn_throw_shape *start, const msyn_atlas_options *o,
                              msyn_atlas_cell *c, char *err, size_t err_len);
/// Build the whole atlas on o->threads (each worker's throw made with
/// make(ctx)): the first row swept outwards along d from the cell nearest the
/// recorded throw's landing, each cell started from the last reachable one;
/// every later row's cell started from the cell below; one job per cell in
/// wavefronts, so columns overlap (above). 0 or a code.
int msyn_throw_atlas_build(msyn_throw_factory make, void *ctx, const msyn_atlas_options *o,
                           msyn_throw_atlas *a, char *err, size_t err_len);
/// The recorded throw's change (pace, pivot, cap) with a shape's numbers.
msyn_skel_throw_change msyn_throw_shape_change(const msyn_throw_atlas *a, const msyn_throw_shape *sh);
/// Pearson's r of the shape's C(t) with the recorded one over every sample
/// of every synergy (so a synergy scaled apart from the others lowers it).
double msyn_throw_shape_correlation(const msyn_throw_atlas *a, const msyn_throw_shape *sh);
/// Cells reachable, and the median correlation and lowest release angle over them.
int msyn_throw_atlas_summary(const msyn_throw_atlas *a, double *median_correlation,
                             double *min_release_angle_deg);

/// Write as JSON (format, version, fingerprints, grid, recorded C(t), cells;
/// no wall times, so a rebuild writes the same bytes); atomically.
int msyn_throw_atlas_write(const char *path, const msyn_throw_atlas *a, char *err, size_t err_len);
/// Read one; MSYN_EIO/MSYN_EPARSE/MSYN_EINVAL naming the file and field for
/// another format or version, a missing or non-finite field, a truncated file.
int msyn_throw_atlas_read(const char *path, msyn_throw_atlas *a, char *err, size_t err_len);
/// 0 if the atlas was built for throw s (same fingerprints, steps, synergies),
/// else MSYN_EINVAL naming what differs (what = the file's name for the message).
int msyn_throw_atlas_check(const msyn_throw_atlas *a, const msyn_skel_throw *s, const char *what,
                           char *err, size_t err_len);

/// Where a thrower stands: spawn point (world), the world's up axis (unit).
typedef struct msyn_thrower_place {
    double position[3];
    double up[3];
} msyn_thrower_place;

/// Settings of msyn_throw_plan (msyn_default_plan_options: brackets).
typedef struct msyn_plan_options {
    msyn_skel_throw *sim;       ///< throw object for the refinement (the atlas's model;
                                ///< predictive stops as the atlas's); NULL: no refinement
    double refine_ms;           ///< wall-clock budget of the refinement (ms) [0: none]
    int max_rollouts;           ///< rollout budget of the refinement [6]
    double tolerance;           ///< m: refinement stops within this [0.005]
    double release_adjust;      ///< s: how far the refinement may move the release [0.05]
} msyn_plan_options;

msyn_plan_options msyn_default_plan_options(void);

/// A planned throw.
typedef struct msyn_planned_throw {
    double d, h;                ///< m: the target's distance and height from the spawn point
    msyn_throw_shape shape;     ///< the C(t) and release to throw
    double heading;             ///< rad about up: the character's heading (def.heading)
    double bearing;             ///< rad: the predicted landing's angle from forward
    double predicted_landing[3];///< world
    double predicted_error;     ///< m: its distance from the target
    int reachable;              ///< 1: every corner interpolated was reachable and the target in the grid
    int refined;                ///< 1: the prediction comes from a rollout of this very throw
    int rollouts;
    double plan_us, refine_ms;  ///< wall times of the interpolation and refinement
} msyn_planned_throw;

/// Plan a throw at target (world) for a thrower at place: interpolation,
/// then the refinement the options allow. 0, or MSYN_EINVAL (non-finite
/// target, an atlas without a reachable cell) / MSYN_EDIVERGED from a rollout.
int msyn_throw_plan(const msyn_throw_atlas *a, const msyn_thrower_place *place,
                    const double target[3], const msyn_plan_options *o,
                    msyn_planned_throw *plan, char *err, size_t err_len);
/// The plan's C(t) (n_target x n_syn, in [0, 1]) into C.
void msyn_throw_plan_coeffs(const msyn_throw_atlas *a, const msyn_planned_throw *plan, double *C);
/// The shape interpolated at (d, h) (no refinement): weights as described
/// above; *reachable as the plan's; the cells' bearing and signed distance
/// error interpolated alike. 0 or MSYN_EINVAL (no reachable cell).
int msyn_throw_atlas_interpolate(const msyn_throw_atlas *a, double d, double h,
                                 msyn_throw_shape *sh, double *bearing, double *dist_error,
                                 int *reachable);

/// A task-space goal (Cruz Ruiz et al. 2015): the reachable cell whose release
/// is nearest release speed (m/s) and angle (degrees above horizontal), in
/// (speed / 1 m/s)^2 + (angle / 10 deg)^2, into *d, *h (the target in the
/// thrower's terms to plan for) and its index into *cell (may be NULL). 0, or
/// MSYN_EINVAL (non-finite goal, no reachable cell).
int msyn_throw_atlas_release_goal(const msyn_throw_atlas *a, double speed, double angle_deg,
                                  double *d, double *h, int *cell);

MSYN_END_DECLS

#endif
