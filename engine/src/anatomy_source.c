/* Pelvis sources by name, for the scenario readers. */
#include "anatomy_source.h"

#include <string.h>

#include "fail.h"
#include "partus/error.h"

int anat_source_from_name(const char *name)
{
    if (name && strcmp(name, "vhf") == 0) return ANAT_SOURCE_VHF;
    return name ? pt_pelvis_type_from_name(name) : PT_ENOENT;
}

const char *anat_source_names(void) { return "gynecoid, android, anthropoid, platypelloid or vhf"; }

int anat_source_build(int source, int decimated, pt_pelvis *out, char *err, size_t errsz)
{
    if (source == ANAT_SOURCE_VHF) {
        char dir[1024];
        if (!pt_anatomy_dir(NULL, dir, sizeof dir)) {
            memset(out, 0, sizeof *out);
            return ptu_fail(err, errsz, PT_ENOENT,
                            "pelvis 'vhf': no anatomy directory (set PARTUS_ANATOMY_DIR to the Visible Human Female pelvis)");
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
