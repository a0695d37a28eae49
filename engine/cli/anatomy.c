/* partus anatomy: write the pelvis (procedural or the Visible Human Female), the fetal head and
 * the trunk as OBJ files in the pelvis frame, with their landmarks and pelvimetry, and the
 * surfaces of the soft tissues generated around that pelvis, for scenarios (contact meshes) and
 * the viewer. The real pelvis is read from the anatomy directory and the
 * files written from it stay outside the repository (out/ is ignored). */
#include "cli.h"
#include "trimesh.h"
#include "partus/anatomy.h"
#include "partus/anatomy_tissue.h"
#include "partus/partus.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* credit: the attribution the source's licence asks for, as a comment line, or NULL. */
static int write_obj(const char *dir, const char *name, const pt_trimesh *m, const char *credit)
{
    char path[1200], tmp[1300];
    snprintf(path, sizeof path, "%s/%s.obj", dir, name);
    snprintf(tmp, sizeof tmp, "%s.partial", path);
    FILE *f = fopen(tmp, "w");
    if (!f) return -1;
    fprintf(f, "# %s, pelvis frame, metres (partus anatomy)\n", name);
    if (credit) fprintf(f, "# %s\n", credit);
    for (int i = 0; i < m->nvert; i++)
        fprintf(f, "v %.7g %.7g %.7g\n", m->vert[3 * i], m->vert[3 * i + 1], m->vert[3 * i + 2]);
    for (int i = 0; i < m->ntri; i++)
        fprintf(f, "f %d %d %d\n", m->tri[3 * i] + 1, m->tri[3 * i + 1] + 1, m->tri[3 * i + 2] + 1);
    if (fclose(f) != 0) return -1;
    return rename(tmp, path);
}

/* The boundary of a tissue (its nodes with the faces that use them) as OBJ; *ntri its faces. */
static int write_tissue(const char *dir, const char *name, const pt_tetmesh *t, const char *credit, int *ntri)
{
    pt_surfmesh s;
    char err[256];
    if (pt_tetmesh_boundary(t, &s, err, sizeof err) != 0) return -1;
    pt_trimesh m = {.nvert = s.nvert, .ntri = s.ntri, .vert = s.vert, .tri = s.tri};
    int rc = write_obj(dir, name, &m, credit);
    *ntri = s.ntri;
    pt_surfmesh_free(&s);
    return rc;
}

typedef struct {
    int nelem, nnode, nfixed, ntri;
} tissue_counts;

static void v3(FILE *f, const char *key, pt_vec3 v, int last)
{
    fprintf(f, "    \"%s\": [%.5f, %.5f, %.5f]%s\n", key, v.x, v.y, v.z, last ? "" : ",");
}

static int write_info(const char *dir, const char *source, const char *credit, const pt_pelvis *p,
                      const tissue_counts *tc, int full)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/anatomy.json", dir);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    const pt_pelvis_landmarks *l = &p->lm;
    fprintf(f, "{\n  \"pelvis\": \"%s\",\n  \"frame\": \"pelvis frame: origin at the inlet centre, +y along the inlet axis, +z anterior, +x maternal left; metres\",\n", source);
    if (credit) {
        fputs("  \"credit\": \"", f);
        for (const char *c = credit; *c; c++) {
            if (*c == '"') fputc('\\', f);
            fputc(*c, f);
        }
        fputs("\",\n", f);
    }
    fprintf(f, "  \"pelvimetry_cm\": {\"conjugate\": %.2f, \"inlet_transverse\": %.2f, \"interspinous\": %.2f, "
               "\"intertuberous\": %.2f, \"outlet_ap\": %.2f},\n",
            100 * p->measured.conjugate_m, 100 * p->measured.inlet_transverse_m, 100 * p->measured.interspinous_m,
            100 * p->measured.intertuberous_m, 100 * p->measured.outlet_ap_m);
    /* the head is through the outlet when past the ischial tuberosities along the inlet axis */
    fprintf(f, "  \"interspinous_y_m\": %.5f,\n  \"outlet_y_m\": %.5f,\n  \"landmarks_m\": {\n",
            0.5 * (l->spine_l.y + l->spine_r.y), 0.5 * (l->tuber_l.y + l->tuber_r.y));
    v3(f, "promontory", l->promontory, 0);
    v3(f, "symph_top", l->symph_top, 0);
    v3(f, "symph_bottom", l->symph_bottom, 0);
    v3(f, "spine_l", l->spine_l, 0);
    v3(f, "spine_r", l->spine_r, 0);
    v3(f, "tuber_l", l->tuber_l, 0);
    v3(f, "tuber_r", l->tuber_r, 0);
    v3(f, "coccyx_tip", l->coccyx_tip, 0);
    v3(f, "sacrococcygeal", l->sacrococcygeal, 1);
    fprintf(f, "  },\n  \"sacroiliac_axis\": {\"origin_m\": [%.5f, %.5f, %.5f], \"x_axis\": [%.5f, %.5f, %.5f]},\n",
            p->sacroiliac.origin.x, p->sacroiliac.origin.y, p->sacroiliac.origin.z, p->sacroiliac.x_axis.x,
            p->sacroiliac.x_axis.y, p->sacroiliac.x_axis.z);
    fprintf(f, "  \"sacrococcygeal_axis\": {\"origin_m\": [%.5f, %.5f, %.5f], \"x_axis\": [%.5f, %.5f, %.5f]},\n",
            p->sacrococcygeal.origin.x, p->sacrococcygeal.origin.y, p->sacrococcygeal.origin.z,
            p->sacrococcygeal.x_axis.x, p->sacrococcygeal.x_axis.y, p->sacrococcygeal.x_axis.z);
    fprintf(f, "  \"tissues\": {\"resolution\": \"%s\"", full ? "full" : "coarse");
    for (int k = 0; k < PTT_TISSUE_NKIND; k++)
        fprintf(f, ",\n    \"%s\": {\"obj\": \"%s.obj\", \"tetrahedra\": %d, \"nodes\": %d, \"fixed_nodes\": %d, \"surface_triangles\": %d}",
                pt_tissue_kind_name(k), pt_tissue_kind_name(k), tc[k].nelem, tc[k].nnode, tc[k].nfixed, tc[k].ntri);
    fprintf(f, "\n  }\n}\n");
    return fclose(f);
}

int cli_anatomy(int argc, char **argv)
{
    const char *pelvis = "gynecoid", *out = "out/anatomy";
    int decimated = 0, full = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--pelvis") == 0 && i + 1 < argc) pelvis = argv[++i];
        else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
        else if (strcmp(argv[i], "--decimated") == 0) decimated = 1;
        else if (strcmp(argv[i], "--full") == 0) full = 1;
        else {
            fprintf(stderr, "usage: partus anatomy [--pelvis gynecoid|android|anthropoid|platypelloid|vhf] "
                            "[--decimated] [--full] [--out DIR]\n");
            return 2;
        }
    }
    char err[1024];
    pt_pelvis pv;
    int rc;
    if (strcmp(pelvis, "vhf") == 0) {
        rc = pt_anatomy_pelvis_vhf(NULL, decimated, &pv, err, sizeof err);
    } else {
        int type = pt_pelvis_type_from_name(pelvis);
        pt_pelvimetry p;
        if (type < 0 || pt_pelvimetry_preset(type, &p) != 0) {
            fprintf(stderr, "partus anatomy: '%s' is not a pelvis; use gynecoid, android, anthropoid, platypelloid or vhf\n", pelvis);
            return 2;
        }
        rc = pt_anatomy_pelvis_procedural(&p, &pv, err, sizeof err);
    }
    if (rc != 0) {
        fprintf(stderr, "partus anatomy: %s\n", err);
        return 1;
    }
    /* the bones and the tissues grown around them are the Visible Human Female's */
    const char *credit = strcmp(pelvis, "vhf") == 0 ? PT_VHF_CREDIT : NULL;
    pt_trimesh head, trunk;
    pt_head_params hp;
    pt_head_info hi;
    pt_trunk_params tp;
    pt_trunk_info ti;
    pt_head_params_default(&hp);
    pt_trunk_params_default(&tp);
    int ok = pt_anatomy_head(&hp, &head, &hi, err, sizeof err) == 0;
    ok = ok && pt_anatomy_trunk(&tp, &trunk, &ti, err, sizeof err) == 0;
    static const char *bone_names[PTT_PELVIS_NBONE] = {"hip_bone_L", "hip_bone_R", "sacrum", "coccyx"};
    if (!ok) fprintf(stderr, "partus anatomy: %s\n", err);
    else if (cli_make_dirs(out) < 0) { fprintf(stderr, "partus anatomy: cannot create %s: %s\n", out, strerror(errno)); ok = 0; }
    for (int b = 0; ok && b < PTT_PELVIS_NBONE; b++)
        if (write_obj(out, bone_names[b], pv.bone[b], credit) != 0) ok = 0;
    tissue_counts tc[PTT_TISSUE_NKIND] = {{0}};
    for (int k = 0; ok && k < PTT_TISSUE_NKIND; k++) {
        pt_tetmesh t;
        int *fixed;
        if (pt_anatomy_tissue(&pv, k, full, &t, &fixed, &tc[k].nfixed, err, sizeof err) != 0) {
            fprintf(stderr, "partus anatomy: %s\n", err);
            ok = 0;
            break;
        }
        tc[k].nelem = t.nelem;
        tc[k].nnode = t.nnode;
        if (write_tissue(out, pt_tissue_kind_name(k), &t, credit, &tc[k].ntri) != 0) ok = 0;
        free(fixed);
        pt_tetmesh_free(&t);
    }
    if (ok && (write_obj(out, "fetal_head", &head, NULL) != 0 || write_obj(out, "fetal_trunk", &trunk, NULL) != 0 ||
               write_info(out, pelvis, credit, &pv, tc, full) != 0)) ok = 0;
    if (ok) {
        int ntri = 0;
        for (int b = 0; b < PTT_PELVIS_NBONE; b++) ntri += pv.bone[b]->ntri;
        printf("%s pelvis (%d triangles), fetal head (BPD %.1f cm, %d triangles), trunk (%d triangles), "
               "pelvic floor, sacrospinous ligaments and cervix (%s: %d, %d and %d tetrahedra) in %s/\n",
               pelvis, ntri, 100 * hp.bpd_m, head.ntri, trunk.ntri, full ? "full" : "coarse", tc[0].nelem, tc[1].nelem,
               tc[2].nelem, out);
    } else if (errno) {
        fprintf(stderr, "partus anatomy: writing %s failed: %s\n", out, strerror(errno));
    }
    if (head.nvert) ptu_trimesh_free(&head);
    if (trunk.nvert) ptu_trimesh_free(&trunk);
    pt_anatomy_pelvis_free(&pv);
    return ok ? 0 : 1;
}
