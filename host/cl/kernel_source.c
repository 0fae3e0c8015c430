/* irid: kernel_source.c -- #include flattening and source lookup. */
#include "cl/kernel_source.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileutil.h"
#include "base/strbuf.h"

#define MAX_DEPTH 16
#define MAX_FILES 64

typedef struct flatten_state {
    irid_source_loader load;
    void *ctx;
    const char *seen[MAX_FILES];
    int nseen;
    irid_strbuf out;
} flatten_state;

int irid_source_load_dir(void *ctx, const char *name, char **text, irid_err *err)
{
    const char *dir = ctx;
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return irid_read_file(path, text, NULL, err);
}

/* If line (of length n) is `#include "name"`, copy name and return 1. */
static int parse_include(const char *line, size_t n, char *name, size_t cap)
{
    size_t i = 0;
    while (i < n && (line[i] == ' ' || line[i] == '\t'))
        i++;
    if (i >= n || line[i] != '#')
        return 0;
    i++;
    while (i < n && (line[i] == ' ' || line[i] == '\t'))
        i++;
    if (n - i < 7 || strncmp(line + i, "include", 7) != 0)
        return 0;
    i += 7;
    while (i < n && (line[i] == ' ' || line[i] == '\t'))
        i++;
    if (i >= n || line[i] != '"')
        return 0;
    size_t s = ++i;
    while (i < n && line[i] != '"')
        i++;
    if (i >= n || i - s + 1 > cap)
        return 0;
    memcpy(name, line + s, i - s);
    name[i - s] = '\0';
    return 1;
}

static int flatten_file(flatten_state *st, const char *name, int depth, irid_err *err)
{
    if (depth > MAX_DEPTH)
        return irid_fail(err, "%s: #include nested deeper than %d", name, MAX_DEPTH);
    for (int i = 0; i < st->nseen; i++)
        if (strcmp(st->seen[i], name) == 0)
            return 0;
    if (st->nseen >= MAX_FILES)
        return irid_fail(err, "%s: more than %d kernel files included", name, MAX_FILES);
    char *text = NULL;
    if (st->load(st->ctx, name, &text, err) != 0)
        return -1;
    char *kept = malloc(strlen(name) + 1);
    if (!kept) {
        free(text);
        return irid_fail(err, "out of memory");
    }
    strcpy(kept, name);
    st->seen[st->nseen++] = kept;

    irid_sb_printf(&st->out, "#line 1 \"%s\"\n", name);
    const char *p = text;
    int lineno = 1;
    while (*p) {
        const char *e = strchr(p, '\n');
        size_t n = e ? (size_t)(e - p) : strlen(p);
        char inc[256];
        if (parse_include(p, n, inc, sizeof inc)) {
            if (flatten_file(st, inc, depth + 1, err) != 0) {
                irid_fail_context(err, "%s:%d: in #include \"%s\"", name, lineno, inc);
                free(text);
                return -1;
            }
            irid_sb_printf(&st->out, "#line %d \"%s\"\n", lineno + 1, name);
        } else {
            irid_sb_append(&st->out, p, n);
            irid_sb_append(&st->out, "\n", 1);
        }
        lineno++;
        p = e ? e + 1 : p + n;
    }
    free(text);
    return 0;
}

int irid_flatten_source(const char *entry, irid_source_loader load, void *ctx, char **out,
                        irid_err *err)
{
    flatten_state st;
    st.load = load;
    st.ctx = ctx;
    st.nseen = 0;
    irid_sb_init(&st.out);
    int rc = flatten_file(&st, entry, 0, err);
    for (int i = 0; i < st.nseen; i++)
        free((void *)st.seen[i]);
    if (rc != 0) {
        irid_sb_free(&st.out);
        return -1;
    }
    *out = irid_sb_take(&st.out);
    return *out ? 0 : irid_fail(err, "out of memory flattening %s", entry);
}

#ifndef IRID_EMBED_TOOL
extern const irid_source_file irid_embedded_kernels[];
extern const size_t irid_embedded_kernel_count;

int irid_kernel_source(const char *dir, const char *entry, char **out, irid_err *err)
{
    if (dir && dir[0])
        return irid_flatten_source(entry, irid_source_load_dir, (void *)dir, out, err);
    for (size_t i = 0; i < irid_embedded_kernel_count; i++) {
        if (strcmp(irid_embedded_kernels[i].name, entry) == 0) {
            size_t n = strlen(irid_embedded_kernels[i].text);
            *out = malloc(n + 1);
            if (!*out)
                return irid_fail(err, "out of memory");
            memcpy(*out, irid_embedded_kernels[i].text, n + 1);
            return 0;
        }
    }
    return irid_fail(err, "no embedded kernel named '%s' (rebuild irid, or set IRID_KERNEL_DIR)",
                     entry);
}
#endif
