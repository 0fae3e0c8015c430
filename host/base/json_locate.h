/* irid: json_locate.h -- the line and column of a value in a JSON text, found
 * by its path, for error messages.
 *
 * jansson reports positions for syntax errors only; once a document has
 * parsed, its values carry no positions.  A semantic error (a wrong type, a
 * number out of range, an unknown or missing key) is therefore located by
 * re-scanning the original text along the value's path with the small
 * tokenizer here, so that a message can read
 *     scene.json:14:22: objects[2].material.base.type: unknown base type ...
 *
 * Paths: steps joined by '.', each an object key or an array index "[i]";
 * "" is the root.  A key that is not an identifier ([A-Za-z_][A-Za-z0-9_]*)
 * is written ["..."] with JSON string escapes, so every key has a path:
 *     objects[2].material.base.type     lights[0]["odd.key"]     [3][0]
 *
 * Positions: lines and columns count from 1.  A column counts Unicode
 * characters (UTF-8 continuation bytes do not advance it) and a tab is one
 * column, as in jansson's syntax errors; a line ends at '\n', so CRLF text
 * gives the same lines and columns as LF text. */
#ifndef IRID_JSON_LOCATE_H
#define IRID_JSON_LOCATE_H

#include <stddef.h>

#include "base/irid_error.h"

/* Enough for every path irid writes; longer paths are cut (and then simply
 * not found, which degrades a message to "file: path: ..."). */
#define IRID_JSON_PATH_CAP 512

typedef struct irid_json_pos {
    int line;      /* 1-based */
    int column;    /* 1-based, in Unicode characters */
    size_t offset; /* byte offset into the text */
} irid_json_pos;

/* Which token of the last step to point at. */
typedef enum irid_json_target {
    IRID_JSON_AT_VALUE, /* the first character of the value */
    IRID_JSON_AT_KEY    /* the opening quote of the last step's key (an
                           unknown-key error); the value for an index step */
} irid_json_target;

/* Locate `path` in text[0..len) (the text need not be NUL-terminated).
 * Returns 1 when the whole path was found (pos at its value or key), 0 when
 * only a prefix was (pos at the value of the deepest step found: the object
 * that lacks the key, or the array that is too short -- where a "missing
 * key" error belongs), and -1 when the path is malformed or the text is not
 * JSON along the way (pos is then 1:1). */
int irid_json_locate(const char *text, size_t len, const char *path, irid_json_target target,
                     irid_json_pos *pos);

/* Line and column of a byte offset. */
irid_json_pos irid_json_pos_of(const char *text, size_t len, size_t offset);

/* out = base + ".key" (or base + "[\"key\"]" with escapes when the key is
 * not an identifier; no dot after an empty base), and out = base + "[i]".
 * out may not alias base.  Returns 0, or -1 when the result was cut to fit
 * cap (out is always NUL-terminated). */
int irid_json_path_key(char *out, size_t cap, const char *base, const char *key);
int irid_json_path_index(char *out, size_t cap, const char *base, size_t index);

/* Fail with "name:LINE:COL: path: message", the position from
 * irid_json_locate (a found prefix counts: a missing key is reported at its
 * object).  With text NULL or the path malformed the message is
 * "name: path: message"; with path "" it is "name:LINE:COL: message".
 * Returns -1. */
int irid_json_fail_at(irid_err *err, const char *name, const char *text, size_t len,
                      const char *path, irid_json_target target, const char *fmt, ...)
    __attribute__((format(printf, 7, 8)));

#endif
