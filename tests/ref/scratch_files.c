/* irid: tests/ref/scratch_files.c -- see scratch_files.h. */
#define _POSIX_C_SOURCE 200809L
#include "ref/scratch_files.h"

#include <dirent.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

void ref_path_in(char *out, size_t cap, const char *dir, const char *name)
{
    snprintf(out, cap, "%s/%s", dir, name);
}

int ref_file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

int ref_count_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        n += strstr(e->d_name, ".tmp.") != NULL;
    closedir(d);
    return n;
}
