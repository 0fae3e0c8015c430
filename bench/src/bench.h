/* irid: bench/src/bench.h -- the families of `irid-bench` and the options
 * they share.  Benchmarks print one line of key=value pairs; they are not
 * tests (bench/README.md). */
#ifndef IRID_BENCH_H
#define IRID_BENCH_H

typedef struct irid_bench_opts {
    int device;  /* --device N; -1: $IRID_DEVICE or 0 */
    int verbose; /* --verbose */
} irid_bench_opts;

int irid_bench_film(const irid_bench_opts *o, int argc, char **argv);            /* bench_film.c */
int irid_bench_distance(const irid_bench_opts *o, int argc, char **argv);        /* bench_distance.c */
int irid_bench_render(const irid_bench_opts *o, int argc, char **argv);          /* bench_render.c */
int irid_bench_distance_native(const irid_bench_opts *o, int argc, char **argv); /* bench_distance_native.c */
int irid_bench_march(const irid_bench_opts *o, int argc, char **argv);           /* bench_march.c */
int irid_bench_converge(const irid_bench_opts *o, int argc, char **argv);        /* bench_converge.c */
int irid_bench_stability(const irid_bench_opts *o, int argc, char **argv);       /* bench_stability.c */
int irid_bench_compare(const irid_bench_opts *o, int argc, char **argv);         /* bench_compare.c */

#endif
