/* The Visible Human Female pelvis (HRA 3D reference organ "Pelvis, Female v1.2", Browne and
 * Schlehlein 2022, CC BY 4.0, https://doi.org/10.48539/HBM427.CCRP.887) read from an anatomy
 * directory: the four closed OBJ parts when present, or else the public release GLB, whose hip
 * bones are the compact-bone meshes of pubis, ilium and ischium taken together. The decimated
 * pelvis is read from the *_12k.obj parts; a directory without them (the public release) has its
 * full meshes decimated to about the same budget. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "anatomy_decimate.h"
#include "anatomy_mesh.h"
#include "fail.h"
#include "gltf.h"
#include "partus/anatomy.h"
#include "partus/error.h"

static const char *const obj_names[PTT_PELVIS_NBONE] = {"VH_F_hip_bone_L", "VH_F_hip_bone_R", "VH_F_sacrum", "VH_F_coccyx"};
/* The budgets the full meshes are decimated to where the *_12k.obj parts are missing: those
 * parts' own triangles for the hip bones and sacrum, and the whole coccyx (1,390 triangles; its
 * part has 294). The fetal head touches the coccyx on its way out and no other bone here, and
 * decimated to 294 triangles by edge collapse its tip was cut: the head was born 12% later in
 * labour-lot-vhf than on the mirror's parts (tests/validation/labour_vhf_test.c). */
static const int decimated_triangles[PTT_PELVIS_NBONE] = {4218, 4008, 3534, 1390};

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

/* The four parts as OBJ files with this suffix, when the first is there (1), else 0. */
static int load_objs(const char *dir, const char *suffix, pt_pelvis *pv, int *rc, char *err, size_t errsz)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s%s.obj", dir, obj_names[0], suffix);
    if (access(path, R_OK) != 0) return 0;
    for (int b = 0; b < PTT_PELVIS_NBONE && !*rc; b++) {
        snprintf(path, sizeof path, "%s/%s%s.obj", dir, obj_names[b], suffix);
        if (ptu_trimesh_load_obj(pv->bone[b], path, err, errsz) < 0) *rc = PT_EINVAL;
    }
    return 1;
}

static int decimate_bones(pt_pelvis *pv, char *err, size_t errsz)
{
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) {
        int rc = anat_decimate(pv->bone[b], decimated_triangles[b], err, errsz);
        if (rc) return rc;
    }
    return 0;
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
    if (!rc && !(decimated && load_objs(dir, "_12k", out, &rc, err, errsz))) {
        if (!load_objs(dir, "", out, &rc, err, errsz)) {
            snprintf(path, sizeof path, "%s/VH_F_Pelvis.glb", dir);
            if (access(path, R_OK) != 0)
                rc = ptu_fail(err, errsz, PT_ENOENT, "pelvis: %s has neither %s.obj nor VH_F_Pelvis.glb", dir,
                              obj_names[0]);
            else rc = load_glb(path, out, err, errsz);
        }
        if (!rc && decimated) rc = decimate_bones(out, err, errsz);
    }
    if (!rc) rc = pt_anatomy_pelvis_frame(out, err, errsz);
    if (rc) pt_anatomy_pelvis_free(out);
    return rc;
}
