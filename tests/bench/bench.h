// The benchmark harness: named cases, each timed as the median of >= 5 runs
// after a warm-up; figures printed as a table and written to a flat JSON object.
#ifndef MSYN_BENCH_H
#define MSYN_BENCH_H

/// Monotonic wall-clock seconds.
double bench_now(void);
/// Median of fn(arg) over runs (after one warm-up call); fn returns the figure
/// of one run (for example ns per step, or seconds).
double bench_median(double (*fn)(void *), void *arg, int runs);
/// Record a named figure with its unit and target text (printed and written).
void bench_report(const char *name, double value, const char *unit, const char *target);

/// Benchmark groups, one per file in tests/bench/.
void bench_muscle(void);
void bench_synergy(void);
void bench_skeleton(void);
void bench_pipeline(void);
void bench_throw(void);
void bench_character(void);
void bench_gltf(void);
void bench_atlas(void);
void bench_batch(void);

#endif
