/* irid: tests/ref/data_dir.h -- where the test data (tests/data) is, for
 * the tests and `irid-bench stability`: $IRID_SOURCE_DIR/tests/data when
 * that variable is set and not empty, else the absolute path of the
 * source tree's tests/data that tests/ref/CMakeLists.txt compiled in (so
 * that no environment is needed).  A command-line option (irid-bench's
 * --data) overrides both by not asking. */
#ifndef IRID_TESTREF_DATA_DIR_H
#define IRID_TESTREF_DATA_DIR_H

#include <stddef.h>

/* The data directory into out (cap bytes); 0, or -1 when it did not fit. */
int ref_data_dir(char *out, size_t cap);

/* The data directory, "/" and rel into out; 0, or -1 when it did not fit. */
int ref_data_path(char *out, size_t cap, const char *rel);

#endif /* IRID_TESTREF_DATA_DIR_H */
