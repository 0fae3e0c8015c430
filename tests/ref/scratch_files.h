/* irid: tests/ref/scratch_files.h -- the file-system checks of the tests
 * that write files (images, charts): paths in a scratch directory, whether
 * a file exists, and how many temporaries an atomic write left behind. */
#ifndef IRID_TESTREF_SCRATCH_FILES_H
#define IRID_TESTREF_SCRATCH_FILES_H

#include <stddef.h>

/* dir/name into out (cap bytes). */
void ref_path_in(char *out, size_t cap, const char *dir, const char *name);

/* 1 when path exists. */
int ref_file_exists(const char *path);

/* Entries of dir whose name contains ".tmp." (what an interrupted atomic
 * write would leave); -1 when dir cannot be read. */
int ref_count_temporaries(const char *dir);

#endif /* IRID_TESTREF_SCRATCH_FILES_H */
