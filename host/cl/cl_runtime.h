/* irid: cl_runtime.h -- OpenCL devices, context and queue, program builds
 * (embedded sources, -D specialization, binary cache, build logs) and
 * profiling.  No globals: everything lives in an irid_cl. */
#ifndef IRID_CL_RUNTIME_H
#define IRID_CL_RUNTIME_H

#include <stdio.h>

#include "cl/cl_include.h"
#include "base/irid_error.h"

typedef struct irid_cl {
    cl_platform_id platform;
    cl_device_id device;
    cl_context context;
    cl_command_queue queue; /* in order, profiling enabled */
    int device_index;
    char device_name[256];
    char device_version[256];
    char driver_version[128];
    char platform_name[256];
    cl_device_type type;
    cl_uint compute_units;
    cl_ulong global_mem;
    size_t max_work_group;
    int has_fp64;
    char kernel_dir[1024]; /* non-empty: load kernels from here (IRID_KERNEL_DIR) */
    char cache_dir[1024];  /* non-empty: compiled-program cache */
    int verbose; /* unused: the library's notes go to the log sink (base/log.h), which
                    decides what to show; kept for the callers that still set it */
} irid_cl;

typedef struct irid_program {
    cl_program program;
    int from_cache;  /* 1 when the program binary came from the cache */
    double build_ms; /* wall time of source/binary load and build */
} irid_program;

/* Number of OpenCL devices over all platforms (0 when there is none). */
int irid_cl_device_count(int *count, irid_err *err);

/* Print one line per device: index, name, type, compute units, memory, fp64. */
int irid_cl_list_devices(FILE *out, irid_err *err);

/* The compiled-program cache directory: $IRID_CACHE_DIR ("off" or "none":
 * no cache, dir = ""), else $XDG_CACHE_HOME/irid, else ~/.cache/irid. */
void irid_cl_cache_dir(char *dir, size_t cap);

/* Where PoCL's own cache belongs, below irid's ("" with no cache).  The
 * library never changes the environment: an application that wants PoCL to
 * use it sets POCL_CACHE_DIR to it (unless already set) before its first
 * OpenCL call, as the irid CLI does. */
void irid_cl_pocl_cache_dir(char *dir, size_t cap);

/* Pick the device: `index` >= 0 chooses it; -1 means $IRID_DEVICE, else 0.
 * Sets up the cache (irid_cl_cache_dir) and the kernel source directory
 * ($IRID_KERNEL_DIR, else the embedded sources). */
int irid_cl_open(irid_cl *cl, int index, irid_err *err);
void irid_cl_close(irid_cl *cl);

/* Preferred lane count for wavelength-vectorised kernels on this device:
 * 16 on CPUs (one AVX-512 register), 4 on GPUs, unless IRID_WIDTH is set. */
int irid_cl_preferred_width(const irid_cl *cl);

/* Build kernel entry file `entry` (e.g. "film.cl") with extra `options`
 * (specialization -D flags, -cl-fast-relaxed-math...).  On a compile error
 * the message holds the build log, whose diagnostics name kernel file:line. */
int irid_program_build(irid_cl *cl, const char *entry, const char *options, irid_program *out,
                       irid_err *err);

/* The same, with generated OpenCL C (`generated`, e.g. a scene's modulation
 * functions) placed after the entry file's text, which declares what the
 * generated code defines; its diagnostics name the file "generated".  The
 * cache key covers it. */
int irid_program_build_ex(irid_cl *cl, const char *entry, const char *generated, const char *options,
                          irid_program *out, irid_err *err);
void irid_program_release(irid_program *p);

/* Kernel run time in milliseconds from a profiling event (waits for it). */
double irid_event_ms(cl_event ev);


/* Open several devices, each with its own context and queue (for one host
 * thread per device): the n devices of indices[], or every device when
 * indices is NULL (then at most cap).  *opened gets the count.  On failure
 * none is left open. */
int irid_cl_open_many(irid_cl *cls, int cap, const int *indices, int n, int *opened, irid_err *err);
void irid_cl_close_many(irid_cl *cls, int n);

#endif
