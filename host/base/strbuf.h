/* irid: strbuf.h -- a growable NUL-terminated string buffer. */
#ifndef IRID_STRBUF_H
#define IRID_STRBUF_H

#include <stddef.h>

typedef struct irid_strbuf {
    char *data;
    size_t len;
    size_t cap;
    int oom; /* set once an allocation failed; later appends are ignored */
} irid_strbuf;

void irid_sb_init(irid_strbuf *sb);
void irid_sb_free(irid_strbuf *sb);
void irid_sb_append(irid_strbuf *sb, const char *s, size_t n);
void irid_sb_puts(irid_strbuf *sb, const char *s);
void irid_sb_printf(irid_strbuf *sb, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Hand the buffer to the caller (never NULL unless oom); sb is reset. */
char *irid_sb_take(irid_strbuf *sb);

#endif
