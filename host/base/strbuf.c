/* irid: strbuf.c -- a growable NUL-terminated string buffer. */
#include "base/strbuf.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void irid_sb_init(irid_strbuf *sb)
{
    sb->data = NULL;
    sb->len = sb->cap = 0;
    sb->oom = 0;
}

void irid_sb_free(irid_strbuf *sb)
{
    free(sb->data);
    irid_sb_init(sb);
}

static int reserve(irid_strbuf *sb, size_t extra)
{
    if (sb->oom)
        return -1;
    if (sb->len + extra + 1 <= sb->cap)
        return 0;
    size_t cap = sb->cap ? sb->cap : 256;
    while (cap < sb->len + extra + 1)
        cap *= 2;
    char *d = realloc(sb->data, cap);
    if (!d) {
        sb->oom = 1;
        return -1;
    }
    sb->data = d;
    sb->cap = cap;
    return 0;
}

void irid_sb_append(irid_strbuf *sb, const char *s, size_t n)
{
    if (reserve(sb, n) != 0)
        return;
    memcpy(sb->data + sb->len, s, n);
    sb->len += n;
    sb->data[sb->len] = '\0';
}

void irid_sb_puts(irid_strbuf *sb, const char *s) { irid_sb_append(sb, s, strlen(s)); }

void irid_sb_printf(irid_strbuf *sb, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0 || reserve(sb, (size_t)n) != 0)
        return;
    va_start(ap, fmt);
    vsnprintf(sb->data + sb->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    sb->len += (size_t)n;
}

char *irid_sb_take(irid_strbuf *sb)
{
    if (sb->oom) {
        irid_sb_free(sb);
        return NULL;
    }
    if (!sb->data)
        irid_sb_append(sb, "", 0);
    char *d = sb->data;
    irid_sb_init(sb);
    return d;
}
