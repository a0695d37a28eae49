/* The Visible Human Female pelvis (HRA 3D reference organ "Pelvis, Female v1.2", Browne and
 * Schlehlein 2022, CC BY 4.0, https://doi.org/10.48539/HBM427.CCRP.887) read from an anatomy
 * directory: the four closed OBJ parts when present, or else the public release GLB, whose hip
 * bones are the compact-bone meshes of pubis, ilium and ischium taken together. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "anatomy_mesh.h"
#include "fail.h"
#include "gltf.h"
#include "partus/anatomy.h"
#include "partus/error.h"

static const char *const obj_names[PTT_PELVIS_NBONE] = {"VH_F_hip_bone_L", "VH_F_hip_bone_R", "VH_F_sacrum", "VH_F_coccyx"};

void pt_anatomy_pelvis_free(pt_pelvis *pv)
{
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) {
        if (pv->bone[b]) ptu_trimesh_free(pv->bone[b]);
        free(pv->bone[b]);
    }
    memset(pv, 0, sizeof *pv);
}

static int alloc_bones(pt_pelvis *pv, char *err, size_t errsz)
{
    for (int b = 0; b < PTT_PELVIS_NBONE; b++)
        if (!(pv->bone[b] = calloc(1, sizeof(pt_trimesh)))) return ptu_fail(err, errsz, PT_ENOMEM, "pelvis: out of memory");
    return 0;
}

/* The nodes that make each bone in the release. */
static const char *const glb_nodes[PTT_PELVIS_NBONE][3] = {
    {"VH_F_pubis_compact_bone_L", "VH_F_ilium_compact_bone_L", "VH_F_ischium_compact_bone_L"},
    {"VH_F_pubis_compact_bone_R", "VH_F_ilium_compact_bone_R", "VH_F_ischium_compact_bone_R"},
    {"VH_F_sacrum", NULL, NULL},
    {"VH_F_coccyx", NULL, NULL},
};

static int load_glb(const char *path, pt_pelvis *pv, char *err, size_t errsz)
{
    ptu_glb g;
    int rc = ptu_glb_load(&g, path, err, errsz);
    if (rc) return rc;
    for (int b = 0; b < PTT_PELVIS_NBONE && !rc; b++) {
        anat_builder all = {0};
        for (int k = 0; k < 3 && glb_nodes[b][k] && !rc; k++) {
            int node = ptu_glb_find_node(&g, glb_nodes[b][k]);
            if (node < 0) {
                rc = ptu_fail(err, errsz, PT_EINVAL, "pelvis: %s has no node %s", path, glb_nodes[b][k]);
                break;
            }
            /* Weld each part on its own: the parts touch, and welding across them would join shells. */
            anat_builder part = {0};
            if ((rc = ptu_glb_node_triangles(&g, node, &part, err, errsz)) >= 0) {
                rc = 0;
                part.nv = anat_weld(part.v, part.nv, part.t, &part.nt, 1e-7);
                if (part.nv < 0) rc = ptu_fail(err, errsz, PT_ENOMEM, "pelvis: out of memory");
                else anat_append(&all, &part);
            }
            anat_builder_free(&part);
        }
        if (!rc) rc = anat_finish(&all, pv->bone[b], err, errsz);
        else anat_builder_free(&all);
    }
    ptu_glb_free(&g);
    return rc;
}

int pt_anatomy_pelvis_vhf(const char *dir, int decimated, pt_pelvis *out, char *err, size_t errsz)
{
    char dbuf[1024], path[1200];
    memset(out, 0, sizeof *out);
    if (!dir) dir = pt_anatomy_dir(NULL, dbuf, sizeof dbuf);
    if (!dir)
        return ptu_fail(err, errsz, PT_ENOENT,
                    "pelvis: no anatomy directory (set PARTUS_ANATOMY_DIR or run `make fetch-anatomy`)");
    int rc = alloc_bones(out, err, errsz);
    snprintf(path, sizeof path, "%s/%s%s.obj", dir, obj_names[0], decimated ? "_12k" : "");
    if (!rc && access(path, R_OK) == 0) {
        for (int b = 0; b < PTT_PELVIS_NBONE && !rc; b++) {
            snprintf(path, sizeof path, "%s/%s%s.obj", dir, obj_names[b], decimated ? "_12k" : "");
            if (ptu_trimesh_load_obj(out->bone[b], path, err, errsz) < 0) rc = PT_EINVAL;
        }
    } else if (!rc) {
        snprintf(path, sizeof path, "%s/VH_F_Pelvis.glb", dir);
        if (decimated)
            rc = ptu_fail(err, errsz, PT_ENOENT, "pelvis: %s has no %s_12k.obj; the decimated pelvis needs the *_12k.obj parts",
                      dir, obj_names[0]);
        else if (access(path, R_OK) != 0)
            rc = ptu_fail(err, errsz, PT_ENOENT, "pelvis: %s has neither %s.obj nor VH_F_Pelvis.glb", dir, obj_names[0]);
        else rc = load_glb(path, out, err, errsz);
    }
    if (!rc) rc = pt_anatomy_pelvis_frame(out, err, errsz);
    if (rc) pt_anatomy_pelvis_free(out);
    return rc;
}
