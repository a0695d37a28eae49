/* A directory holding the Visible Human Female release GLB alone, as the public release gives
 * it: a link in /tmp to the mirror's VH_F_Pelvis.glb, for tests of what the engine makes of it. */
#ifndef PARTUS_TEST_RELEASE_DIR_H
#define PARTUS_TEST_RELEASE_DIR_H

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "check.h"

/* Makes the directory from the template dir ("/tmp/...XXXXXX", rewritten in place) with a link
 * to mirror's GLB; 0, or -1 with a failure recorded. */
static inline int release_dir_make(char *dir, const char *mirror)
{
    char src[1200], dst[1200], real[PATH_MAX];
    snprintf(src, sizeof src, "%s/VH_F_Pelvis.glb", mirror);
    /* the link lives in /tmp: it must name the mirror by an absolute path */
    int ok = mkdtemp(dir) != NULL && realpath(src, real) != NULL;
    CHECK_MSG(ok, "cannot make a directory with %s in it", src);
    if (!ok) return -1;
    snprintf(dst, sizeof dst, "%s/VH_F_Pelvis.glb", dir);
    CHECK_EQ_INT(symlink(real, dst), 0);
    return 0;
}

static inline void release_dir_remove(const char *dir)
{
    char dst[1200];
    snprintf(dst, sizeof dst, "%s/VH_F_Pelvis.glb", dir);
    unlink(dst);
    rmdir(dir);
}

#endif
