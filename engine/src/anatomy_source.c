/* Pelvis sources by name, for the scenario readers. */
#include "anatomy_source.h"

#include <stdio.h>
#include <string.h>

#include "fail.h"
#include "partus/error.h"

int anat_source_from_name(const char *name)
{
    if (name && strcmp(name, "vhf") == 0) return ANAT_SOURCE_VHF;
    return name ? pt_pelvis_type_from_name(name) : PT_ENOENT;
}

const char *anat_source_names(void) { return "gynecoid, android, anthropoid, platypelloid or vhf"; }

const char *anat_dir_for(const char *data_dir, char *buf, size_t bufsz)
{
    if (data_dir && data_dir[0]) {
        char root[1024];
        snprintf(root, sizeof root, "%s/../..", data_dir);
        if (pt_anatomy_dir(root, buf, bufsz)) return buf;
    }
    return pt_anatomy_dir(NULL, buf, bufsz);
}

static int source_build(const char *data_dir, int source, int decimated, pt_pelvis *out, char *err, size_t errsz)
{
    if (source == ANAT_SOURCE_VHF) {
        char dir[1024];
        if (!anat_dir_for(data_dir, dir, sizeof dir)) {
            memset(out, 0, sizeof *out);
            return ptu_fail(err, errsz, PT_ENOENT,
                            "pelvis 'vhf': no anatomy directory (" ANAT_DIR_HINT ")");
        }
        return pt_anatomy_pelvis_vhf(dir, decimated, out, err, errsz);
    }
    pt_pelvimetry p;
    if (pt_pelvimetry_preset(source, &p) != 0) {
        memset(out, 0, sizeof *out);
        return ptu_fail(err, errsz, PT_EINVAL, "pelvis: unknown source %d", source);
    }
    return pt_anatomy_pelvis_procedural(&p, out, err, errsz);
}

const pt_pelvis *anat_pelves_get(anat_pelves *c, int source, int decimated, char *err, size_t errsz)
{
    if (source < 0 || source > ANAT_SOURCE_VHF) {
        ptu_fail(err, errsz, PT_EINVAL, "pelvis: unknown source %d", source);
        return NULL;
    }
    /* Only the VHF pelvis has a decimated version; the procedural ones ignore the flag. */
    int k = source == ANAT_SOURCE_VHF && decimated ? ANAT_SOURCE_VHF + 1 : source;
    if (!c->built[k]) {
        if (source_build(c->data_dir, source, decimated, &c->pelvis[k], err, errsz) != 0) return NULL;
        c->built[k] = 1;
    }
    return &c->pelvis[k];
}

void anat_pelves_free(anat_pelves *c)
{
    for (int k = 0; k < ANAT_SOURCE_VHF + 2; k++)
        if (c->built[k]) pt_anatomy_pelvis_free(&c->pelvis[k]);
    memset(c->pelvis, 0, sizeof c->pelvis);
    memset(c->built, 0, sizeof c->built);
}
