/* irid: cl_runtime.c -- OpenCL devices, context, queue, program builds. */
#define _POSIX_C_SOURCE 200809L
#include "cl/cl_runtime.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "base/log.h"
#include "cl/cl_errors.h"
#include "cl/kernel_cache.h"
#include "cl/kernel_source.h"

/* What the OpenCL implementation writes to the process's stderr during a
 * build (PoCL prints clang's "87 warnings generated."), captured: fd 2
 * goes to an unnamed temporary file around the call and comes back after.
 * The library never prints; the text goes to the log or the error. */
typedef struct stderr_capture {
    int saved; /* the original fd 2, or -1 when not redirected */
    FILE *tmp;
} stderr_capture;

static void capture_begin(stderr_capture *c)
{
    c->saved = -1;
    c->tmp = tmpfile();
    if (!c->tmp)
        return;
    fflush(stderr);
    c->saved = dup(2);
    if (c->saved < 0 || dup2(fileno(c->tmp), 2) < 0) {
        if (c->saved >= 0)
            close(c->saved);
        c->saved = -1;
        fclose(c->tmp);
        c->tmp = NULL;
    }
}

/* Restore fd 2; returns the captured text (malloc'd, trailing newlines
 * cut; NULL when there was none). */
static char *capture_end(stderr_capture *c)
{
    if (c->saved < 0)
        return NULL;
    fflush(stderr);
    dup2(c->saved, 2);
    close(c->saved);
    c->saved = -1;
    char *text = NULL;
    long n = ftell(c->tmp);
    if (n > 0) {
        size_t cap = n > 65536 ? 65536 : (size_t)n;
        text = malloc(cap + 1);
        rewind(c->tmp);
        if (text) {
            size_t got = fread(text, 1, cap, c->tmp);
            while (got > 0 && (text[got - 1] == '\n' || text[got - 1] == '\r'))
                got--;
            text[got] = '\0';
            if (got == 0) {
                free(text);
                text = NULL;
            }
        }
    }
    fclose(c->tmp);
    c->tmp = NULL;
    return text;
}

#define MAX_PLATFORMS 16
#define MAX_DEVICES 64

typedef struct device_list {
    cl_platform_id platform[MAX_DEVICES];
    cl_device_id device[MAX_DEVICES];
    int count;
} device_list;

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

void irid_cl_cache_dir(char *dir, size_t cap)
{
    const char *env = getenv("IRID_CACHE_DIR");
    dir[0] = '\0';
    if (env && (strcmp(env, "off") == 0 || strcmp(env, "none") == 0))
        return;
    if (env && env[0])
        snprintf(dir, cap, "%s", env);
    else if (getenv("XDG_CACHE_HOME") && getenv("XDG_CACHE_HOME")[0])
        snprintf(dir, cap, "%s/irid", getenv("XDG_CACHE_HOME"));
    else if (getenv("HOME") && getenv("HOME")[0])
        snprintf(dir, cap, "%s/.cache/irid", getenv("HOME"));
}

void irid_cl_pocl_cache_dir(char *dir, size_t cap)
{
    char base[1024];
    irid_cl_cache_dir(base, sizeof base);
    dir[0] = '\0';
    if (base[0] && cap > 0)
        snprintf(dir, cap, "%s/pocl", base);
}

static int enumerate(device_list *dl, irid_err *err)
{
    cl_platform_id plats[MAX_PLATFORMS];
    cl_uint np = 0;
    dl->count = 0;
    cl_int rc = clGetPlatformIDs(MAX_PLATFORMS, plats, &np);
    if (rc == -1001 /* CL_PLATFORM_NOT_FOUND_KHR */ || (rc == CL_SUCCESS && np == 0))
        return 0;
    if (rc != CL_SUCCESS)
        return irid_cl_fail(err, "clGetPlatformIDs", rc);
    if (np > MAX_PLATFORMS)
        np = MAX_PLATFORMS;
    for (cl_uint p = 0; p < np; p++) {
        cl_device_id devs[MAX_DEVICES];
        cl_uint nd = 0;
        rc = clGetDeviceIDs(plats[p], CL_DEVICE_TYPE_ALL, MAX_DEVICES, devs, &nd);
        if (rc == CL_DEVICE_NOT_FOUND)
            continue;
        if (rc != CL_SUCCESS)
            return irid_cl_fail(err, "clGetDeviceIDs", rc);
        for (cl_uint d = 0; d < nd && d < MAX_DEVICES && dl->count < MAX_DEVICES; d++) {
            dl->platform[dl->count] = plats[p];
            dl->device[dl->count] = devs[d];
            dl->count++;
        }
    }
    return 0;
}

int irid_cl_device_count(int *count, irid_err *err)
{
    device_list dl;
    if (enumerate(&dl, err) != 0)
        return -1;
    *count = dl.count;
    return 0;
}

static const char *type_name(cl_device_type t)
{
    if (t & CL_DEVICE_TYPE_GPU)
        return "GPU";
    if (t & CL_DEVICE_TYPE_CPU)
        return "CPU";
    if (t & CL_DEVICE_TYPE_ACCELERATOR)
        return "accelerator";
    return "other";
}

static int query_device(irid_cl *cl, irid_err *err)
{
    cl_device_id d = cl->device;
    IRID_CL_TRY(err, clGetDeviceInfo(d, CL_DEVICE_NAME, sizeof cl->device_name, cl->device_name, NULL));
    IRID_CL_TRY(err, clGetDeviceInfo(d, CL_DEVICE_VERSION, sizeof cl->device_version,
                                     cl->device_version, NULL));
    IRID_CL_TRY(err, clGetDeviceInfo(d, CL_DRIVER_VERSION, sizeof cl->driver_version,
                                     cl->driver_version, NULL));
    IRID_CL_TRY(err, clGetPlatformInfo(cl->platform, CL_PLATFORM_NAME, sizeof cl->platform_name,
                                       cl->platform_name, NULL));
    IRID_CL_TRY(err, clGetDeviceInfo(d, CL_DEVICE_TYPE, sizeof cl->type, &cl->type, NULL));
    IRID_CL_TRY(err, clGetDeviceInfo(d, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof cl->compute_units,
                                     &cl->compute_units, NULL));
    IRID_CL_TRY(err, clGetDeviceInfo(d, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof cl->global_mem,
                                     &cl->global_mem, NULL));
    IRID_CL_TRY(err, clGetDeviceInfo(d, CL_DEVICE_MAX_WORK_GROUP_SIZE, sizeof cl->max_work_group,
                                     &cl->max_work_group, NULL));
    cl_device_fp_config fp64 = 0;
    cl_int rc = clGetDeviceInfo(d, CL_DEVICE_DOUBLE_FP_CONFIG, sizeof fp64, &fp64, NULL);
    cl->has_fp64 = rc == CL_SUCCESS && fp64 != 0;
    return 0;
}

int irid_cl_list_devices(FILE *out, irid_err *err)
{
    device_list dl;
    if (enumerate(&dl, err) != 0)
        return -1;
    if (dl.count == 0)
        return irid_fail(err, "no OpenCL device found: install an OpenCL driver "
                              "(tools/install-deps.sh installs PoCL's CPU device)");
    fprintf(out, "%-3s %-44s %-5s %5s %10s %5s  %s\n", "#", "device", "type", "units", "memory",
            "fp64", "platform / driver");
    for (int i = 0; i < dl.count; i++) {
        irid_cl cl;
        memset(&cl, 0, sizeof cl);
        cl.platform = dl.platform[i];
        cl.device = dl.device[i];
        if (query_device(&cl, err) != 0)
            return -1;
        fprintf(out, "%-3d %-44.44s %-5s %5u %7.1f GB %5s  %s / %s\n", i, cl.device_name,
                type_name(cl.type), cl.compute_units, cl.global_mem / 1e9,
                cl.has_fp64 ? "yes" : "no", cl.platform_name, cl.driver_version);
    }
    return 0;
}

static int parse_index(const char *s, int *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end != '\0' || v < 0 || v > 1000000)
        return -1;
    *out = (int)v;
    return 0;
}

int irid_cl_open(irid_cl *cl, int index, irid_err *err)
{
    memset(cl, 0, sizeof *cl);
    irid_cl_cache_dir(cl->cache_dir, sizeof cl->cache_dir);
    const char *kd = getenv("IRID_KERNEL_DIR");
    if (kd && kd[0])
        snprintf(cl->kernel_dir, sizeof cl->kernel_dir, "%s", kd);
    const char *why = "--device";
    if (index < 0) {
        const char *env = getenv("IRID_DEVICE");
        index = 0;
        why = "default";
        if (env && env[0]) {
            why = "IRID_DEVICE";
            if (parse_index(env, &index) != 0)
                return irid_fail(err, "IRID_DEVICE='%s' is not a device number (see 'irid devices')",
                                 env);
        }
    }
    device_list dl;
    if (enumerate(&dl, err) != 0)
        return -1;
    if (dl.count == 0)
        return irid_fail(err, "no OpenCL device found: install an OpenCL driver "
                              "(tools/install-deps.sh installs PoCL's CPU device)");
    if (index >= dl.count)
        return irid_fail(err, "%s selects device %d, but the valid range is 0..%d (%d device%s; "
                              "see 'irid devices')",
                         why, index, dl.count - 1, dl.count, dl.count == 1 ? "" : "s");
    cl->device_index = index;
    cl->platform = dl.platform[index];
    cl->device = dl.device[index];
    if (query_device(cl, err) != 0)
        return -1;
    cl_int rc;
    cl->context = clCreateContext(NULL, 1, &cl->device, NULL, NULL, &rc);
    if (rc != CL_SUCCESS)
        return irid_cl_fail(err, "clCreateContext", rc);
    cl->queue = clCreateCommandQueue(cl->context, cl->device, CL_QUEUE_PROFILING_ENABLE, &rc);
    if (rc != CL_SUCCESS) {
        clReleaseContext(cl->context);
        cl->context = NULL;
        return irid_cl_fail(err, "clCreateCommandQueue", rc);
    }
    return 0;
}

void irid_cl_close(irid_cl *cl)
{
    if (cl->queue)
        clReleaseCommandQueue(cl->queue);
    if (cl->context)
        clReleaseContext(cl->context);
    cl->queue = NULL;
    cl->context = NULL;
}

int irid_cl_preferred_width(const irid_cl *cl)
{
    const char *env = getenv("IRID_WIDTH");
    if (env && env[0]) {
        int w = atoi(env);
        if (w == 1 || w == 2 || w == 4 || w == 8 || w == 16)
            return w;
    }
    return (cl->type & CL_DEVICE_TYPE_CPU) ? 16 : 4;
}

static uint64_t program_key(const irid_cl *cl, const char *options, const char *src)
{
    uint64_t h = IRID_HASH_SEED;
    h = irid_hash64(h, cl->device_name, strlen(cl->device_name) + 1);
    h = irid_hash64(h, cl->device_version, strlen(cl->device_version) + 1);
    h = irid_hash64(h, cl->driver_version, strlen(cl->driver_version) + 1);
    h = irid_hash64(h, options, strlen(options) + 1);
    h = irid_hash64(h, src, strlen(src) + 1);
    return h;
}

static char *build_log(const irid_cl *cl, cl_program prog)
{
    size_t n = 0;
    if (clGetProgramBuildInfo(prog, cl->device, CL_PROGRAM_BUILD_LOG, 0, NULL, &n) != CL_SUCCESS)
        return NULL;
    char *log = malloc(n + 1);
    if (!log)
        return NULL;
    if (clGetProgramBuildInfo(prog, cl->device, CL_PROGRAM_BUILD_LOG, n, log, NULL) != CL_SUCCESS) {
        free(log);
        return NULL;
    }
    log[n] = '\0';
    return log;
}

static void store_binary(const irid_cl *cl, cl_program prog, uint64_t key)
{
    size_t size = 0;
    if (clGetProgramInfo(prog, CL_PROGRAM_BINARY_SIZES, sizeof size, &size, NULL) != CL_SUCCESS ||
        size == 0)
        return;
    unsigned char *bin = malloc(size);
    if (!bin)
        return;
    unsigned char *bins[1] = {bin};
    irid_err err;
    if (clGetProgramInfo(prog, CL_PROGRAM_BINARIES, sizeof bins, bins, NULL) == CL_SUCCESS &&
        irid_cache_store(cl->cache_dir, key, bin, size, &err) != 0)
        irid_logf(IRID_LOG_VERBOSE, "warning: kernel cache not written: %s", err.msg);
    free(bin);
}

int irid_program_build(irid_cl *cl, const char *entry, const char *options, irid_program *out,
                       irid_err *err)
{
    return irid_program_build_ex(cl, entry, NULL, options, out, err);
}

int irid_program_build_ex(irid_cl *cl, const char *entry, const char *generated, const char *options,
                          irid_program *out, irid_err *err)
{
    double t0 = now_ms();
    memset(out, 0, sizeof *out);
    char *src = NULL;
    if (irid_kernel_source(cl->kernel_dir, entry, &src, err) != 0)
        return -1;
    if (generated && generated[0]) { /* generated code goes after the entry's text */
        size_t a = strlen(generated), b = strlen(src);
        static const char mark[] = "\n#line 1 \"generated\"\n";
        char *joined = malloc(b + sizeof mark + a + 2);
        if (!joined) {
            free(src);
            return irid_fail(err, "out of memory");
        }
        memcpy(joined, src, b);
        memcpy(joined + b, mark, sizeof mark - 1);
        memcpy(joined + b + sizeof mark - 1, generated, a);
        joined[b + sizeof mark - 1 + a] = '\n';
        joined[b + sizeof mark + a] = '\0';
        free(src);
        src = joined;
    }
    char opts[4096];
    snprintf(opts, sizeof opts, "-cl-std=CL1.2 %s", options ? options : "");
    uint64_t key = program_key(cl, opts, src);
    cl_int rc;

    unsigned char *bin = NULL;
    size_t blen = 0;
    if (cl->cache_dir[0] && irid_cache_load(cl->cache_dir, key, &bin, &blen)) {
        const unsigned char *bins[1] = {bin};
        cl_int bstatus = CL_SUCCESS;
        cl_program p = clCreateProgramWithBinary(cl->context, 1, &cl->device, &blen, bins,
                                                 &bstatus, &rc);
        free(bin);
        if (rc == CL_SUCCESS && bstatus == CL_SUCCESS &&
            clBuildProgram(p, 1, &cl->device, opts, NULL, NULL) == CL_SUCCESS) {
            out->program = p;
            out->from_cache = 1;
            out->build_ms = now_ms() - t0;
            free(src);
            irid_logf(IRID_LOG_VERBOSE, "%s loaded from kernel cache in %.1f ms", entry, out->build_ms);
            return 0;
        }
        if (rc == CL_SUCCESS)
            clReleaseProgram(p);
    }

    const char *srcs[1] = {src};
    cl_program p = clCreateProgramWithSource(cl->context, 1, srcs, NULL, &rc);
    if (rc != CL_SUCCESS) {
        free(src);
        return irid_cl_fail(err, "clCreateProgramWithSource", rc);
    }
    stderr_capture cap;
    capture_begin(&cap);
    rc = clBuildProgram(p, 1, &cl->device, opts, NULL, NULL);
    char *said = capture_end(&cap);
    if (rc != CL_SUCCESS) {
        char *log = build_log(cl, p);
        irid_fail(err, "clBuildProgram failed: %s (%d) for kernel %s with options '%s'%s\n%s%s%s",
                  irid_cl_error_name(rc), (int)rc, entry, opts,
                  cl->kernel_dir[0] ? " (sources from IRID_KERNEL_DIR)" : "",
                  log ? log : "(no build log)", said ? "\ncompiler output:\n" : "",
                  said ? said : "");
        free(log);
        free(said);
        free(src);
        clReleaseProgram(p);
        return -1;
    }
    if (said)
        irid_logf(IRID_LOG_VERBOSE, "%s: compiler output: %s", entry, said);
    free(said);
    free(src);
    if (cl->cache_dir[0])
        store_binary(cl, p, key);
    out->program = p;
    out->build_ms = now_ms() - t0;
    irid_logf(IRID_LOG_VERBOSE, "%s compiled in %.1f ms (options: %s)", entry, out->build_ms, opts);
    return 0;
}

void irid_program_release(irid_program *p)
{
    if (p->program)
        clReleaseProgram(p->program);
    p->program = NULL;
}

double irid_event_ms(cl_event ev)
{
    cl_ulong a = 0, b = 0;
    clWaitForEvents(1, &ev);
    if (clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_START, sizeof a, &a, NULL) != CL_SUCCESS ||
        clGetEventProfilingInfo(ev, CL_PROFILING_COMMAND_END, sizeof b, &b, NULL) != CL_SUCCESS)
        return -1.0;
    return (double)(b - a) * 1e-6;
}

/* ------------------------------------------------------ several devices */

void irid_cl_close_many(irid_cl *cls, int n)
{
    for (int i = 0; i < n; i++)
        irid_cl_close(&cls[i]);
}

int irid_cl_open_many(irid_cl *cls, int cap, const int *indices, int n, int *opened, irid_err *err)
{
    *opened = 0;
    int count = n;
    if (!indices && irid_cl_device_count(&count, err) != 0)
        return -1;
    if (count < 1)
        return irid_fail(err, "no OpenCL device found: install an OpenCL driver "
                              "(tools/install-deps.sh installs PoCL's CPU device)");
    if (count > cap)
        return irid_fail(err, "%d devices asked for, at most %d can be used together", count, cap);
    for (int i = 0; i < count; i++) {
        for (int j = 0; indices && j < i; j++)
            if (indices[j] == indices[i]) {
                irid_cl_close_many(cls, i);
                return irid_fail(err, "device %d is named twice", indices[i]);
            }
        if (irid_cl_open(&cls[i], indices ? indices[i] : i, err) != 0) {
            irid_cl_close_many(cls, i);
            return -1;
        }
    }
    *opened = count;
    return 0;
}
