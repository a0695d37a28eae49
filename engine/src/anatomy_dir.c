/* Where the Visible Human Female pelvis is read from: a configured directory, the copy that
 * `make fetch-anatomy` leaves in assets/anatomy/vhf, or the local mirror beside the repository. */
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "partus/anatomy.h"

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

const char *pt_anatomy_dir(const char *root, char *buf, size_t bufsz)
{
    const char *env = getenv("PARTUS_ANATOMY_DIR");
    if (env && env[0]) {
        snprintf(buf, bufsz, "%s", env);
        return buf;
    }
    const char *sub[] = {"assets/anatomy/vhf", "../shared/anatomy/vhf-pelvis"};
    for (int i = 0; i < 2; i++) {
        snprintf(buf, bufsz, "%s/%s", root && root[0] ? root : ".", sub[i]);
        if (is_dir(buf)) return buf;
    }
    return NULL;
}
