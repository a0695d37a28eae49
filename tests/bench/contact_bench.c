/* Contact cost per step.
 *   contact.head_vs_pelvis_us.12k / .50k: the rigid contact stage of pt_step (broad phase, MPR
 *     narrow phase, manifold, forces) for the fetal head wedged in the bony pelvis. The Visible
 *     Human pelvis (4 bones, 12,054 and 66,758 triangles) when PARTUS_ANATOMY_DIR or
 *     ../shared/anatomy beside the repository holds it, else procedural funnels of the same sizes
 *     (contact.anatomy_real says which).
 *   contact.tissue_us: projection of the nodes of a pelvic-floor sheet at the thesis's resolution
 *     (18,792 tetrahedra, 4,440 nodes) against the head pressed 5 mm into it; _mesh_us the same
 *     against the head's own tessellated shape (9,024 triangles, 4 mm distance field as filter).
 * Times are CPU time of the calling thread, so that other load on the machine does not count.
 * Each figure is the median of several timed runs; the ratio keys compare runs made side by side. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "arena.h"
#include "contact_model.h"
#include "contact_step.h"
#include "contact_tissue.h"
#include "partus/partus.h"

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return v[n / 2];
}

static int find_anatomy(char *dir, size_t n)
{
    const char *env = getenv("PARTUS_ANATOMY_DIR"), *root = getenv("PARTUS_ROOT");
    char cand[3][512];
    snprintf(cand[0], sizeof cand[0], "%s", env ? env : "");
    snprintf(cand[1], sizeof cand[1], "%s/../shared/anatomy", root ? root : ".");
    snprintf(cand[2], sizeof cand[2], "%s/../../shared/anatomy", root ? root : ".");
    for (int i = 0; i < 3; i++) {
        char probe[1024];
        snprintf(probe, sizeof probe, "%.500s/vhf-pelvis/VH_F_sacrum_12k.obj", cand[i]);
        char abs[PATH_MAX];
        if (cand[i][0] && access(probe, R_OK) == 0 && realpath(cand[i], abs)) {
            snprintf(dir, n, "%.500s", abs);
            return 1;
        }
    }
    return 0;
}

static pt_model *pelvis_model(const char *anatomy, const char *suffix, int procedural_tris)
{
    char meshes[4096] = "", json[8192], err[2048] = "";
    if (anatomy) {
        static const char *bones[] = {"hip_bone_L", "hip_bone_R", "sacrum", "coccyx"};
        size_t at = 0;
        for (int i = 0; i < 4; i++)
            at += (size_t)snprintf(meshes + at, sizeof meshes - at, "%s{\"body\": \"pelvis\", \"obj\": \"%s/vhf-pelvis/VH_F_%s%s.obj\"}",
                                   i ? ", " : "", anatomy, bones[i], suffix);
    } else {
        /* 4 nseg nring + 4 nseg triangles with nring = nseg / 3. */
        int nseg = 3;
        while (4 * nseg * (nseg / 3) + 4 * nseg < procedural_tris) nseg += 3;
        snprintf(meshes, sizeof meshes,
                 "{\"body\": \"pelvis\", \"position_m\": [-0.009, 0.021, -0.117], \"funnel\": {\"top_radius_m\": 0.075,"
                 " \"bottom_radius_m\": 0.045, \"height_m\": 0.12, \"segments\": %d, \"rings\": %d}}",
                 nseg, nseg / 3);
    }
    /* The head between the ischial spines (landmarks of pelvimetry_VH_F.json), scaled below. */
    snprintf(json, sizeof json,
             "{\"name\": \"contact-bench\", \"time_step_s\": 0.001, \"gravity\": true,"
             " \"bodies\": [{\"name\": \"pelvis\", \"mass_kg\": 10, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
             "  {\"name\": \"head\", \"mass_kg\": 1.5, \"position_m\": [-0.009, 0.021, -0.117],"
             "   \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}}],"
             " \"contact\": {\"stiffness_n_per_m\": 1e5, \"meshes\": [%s]}}",
             meshes);
    pt_spec *s = pt_spec_parse(json, strlen(json), err, sizeof err);
    if (!s) {
        fprintf(stderr, "contact_bench: %s\n", err);
        return NULL;
    }
    pt_model *m = pt_compile(s, err, sizeof err);
    pt_spec_free(s);
    if (!m) fprintf(stderr, "contact_bench: %s\n", err);
    return m;
}

static void contact_stage(const pt_model *m, pt_data *d)
{
    size_t mark = arena_mark(d);
    rigid_system s;
    rigid_system_begin(&s, m, d, m->dt);
    contact_apply(&s);
    arena_release(d, mark);
}

static double deepest(const pt_model *m, const pt_data *d)
{
    double w = -1;
    for (int i = 0; i < pt_contact_count(m, d); i++) {
        pt_contact c;
        pt_contact_get(m, d, i, &c);
        w = fmax(w, c.depth);
    }
    return w;
}

/* Grows the head about its centre until its deepest contact is 1 mm, then times the stage. */
static double head_vs_pelvis(pt_model *m, int *npoint, int *ntri)
{
    pt_data *d = pt_data_create(m);
    pt_convex *head = &m->contact->convex[0];
    const double base[3] = {head->size[0], head->size[1], head->size[2]};
    double lo = 0.5, hi = 3.0;
    for (int it = 0; it < 40; it++) {
        double f = 0.5 * (lo + hi);
        for (int k = 0; k < 3; k++) head->size[k] = f * base[k];
        memset(d->contact_state, 0, contact_state_len(m) * sizeof(double));
        contact_stage(m, d);
        if (deepest(m, d) > 1e-3) hi = f;
        else lo = f;
    }
    for (int k = 0; k < 3; k++) head->size[k] = hi * base[k];
    contact_stage(m, d);
    *npoint = pt_contact_count(m, d);
    *ntri = 0;
    for (int i = 0; i < m->contact->nmesh; i++) *ntri += m->contact->mesh[i].mesh.ntri;
    double runs[9];
    for (int r = 0; r < 9; r++) {
        int reps = 200;
        double t0 = now_us();
        for (int i = 0; i < reps; i++) contact_stage(m, d);
        runs[r] = (now_us() - t0) / reps;
    }
    pt_data_free(d);
    return median(runs, 9);
}

/* The pelvic-floor sheet: 36 x 29 x 3 cells of 6 tetrahedra (18,792), 37 x 30 x 4 nodes. */
enum { SX = 37, SY = 4, SZ = 30, SN = SX * SY * SZ };

static double tissue(int use_mesh)
{
    static double x[3 * SN], x0[3 * SN], mass[SN];
    int k = 0;
    for (int i = 0; i < SX; i++)
        for (int j = 0; j < SY; j++)
            for (int l = 0; l < SZ; l++, k++) {
                x0[3 * k] = 0.12 * (i / 36.0 - 0.5);
                x0[3 * k + 1] = -0.015 * j / 3.0;
                x0[3 * k + 2] = 0.10 * (l / 29.0 - 0.5);
                mass[k] = 1000 * 0.12 * 0.10 * 0.015 / SN;
            }
    pt_convex e = {.type = PTT_CONVEX_ELLIPSOID, .size = {0.047, 0.05, 0.0575}};
    pt_trimesh m;
    pt_bvh t;
    ptu_trimesh_ellipsoid(&m, 0.047, 0.05, 0.0575, 96, 48);
    ptu_bvh_build(&t, &m, NULL, 0);
    pt_vec3 c = {0.001, 0.05 - 0.005, 0.002};
    pt_sdf sdf;
    ptu_sdf_build(&sdf, &m, &t, 0.004, NULL, 0);
    pt_tissue_body b = {use_mesh ? NULL : &e, &m, &t, &sdf, c, ptu_q_axis_angle(ptu_v3(1, 0, 0), 0.3), {c, {0, -0.01, 0}, {0, 0, 0}}};
    pt_tissue_contact_params p = {0.3};
    double runs[9];
    for (int r = 0; r < 9; r++) {
        double total = 0;
        int reps = 50;
        for (int i = 0; i < reps; i++) {
            memcpy(x, x0, sizeof x);
            pt_wrench w = {{0, 0, 0}, {0, 0, 0}};
            double t0 = now_us();
            ptu_tissue_project(&p, &b, SN, x, x0, mass, NULL, 1e-4, &w);
            total += now_us() - t0;
        }
        runs[r] = total / reps;
    }
    ptu_sdf_free(&sdf);
    ptu_bvh_free(&t);
    ptu_trimesh_free(&m);
    return median(runs, 9);
}

int main(void)
{
    char anatomy[600];
    int real = find_anatomy(anatomy, sizeof anatomy);
    printf("contact.anatomy_real %d\n", real);
    const char *suffix[2] = {"_12k", ""}, *key[2] = {"12k", "50k"};
    const int procedural[2] = {12054, 66758};
    double us[2] = {0, 0};
    for (int i = 0; i < 2; i++) {
        pt_model *m = pelvis_model(real ? anatomy : NULL, suffix[i], procedural[i]);
        if (!m) return 1;
        int np, nt;
        us[i] = head_vs_pelvis(m, &np, &nt);
        printf("contact.head_vs_pelvis_us.%s %.2f\n", key[i], us[i]);
        printf("contact.head_vs_pelvis_points.%s %d\n", key[i], np);
        printf("contact.pelvis_triangles.%s %d\n", key[i], nt);
        pt_model_free(m);
    }
    printf("contact.head_vs_pelvis_ratio_50k_to_12k %.3f\n", us[1] / us[0]);
    double tc = tissue(0), tm = tissue(1);
    printf("contact.tissue_us %.2f\n", tc);
    printf("contact.tissue_mesh_us %.2f\n", tm);
    printf("contact.tissue_nodes %d\n", SN);
    printf("contact.tissue_ratio_mesh_to_convex %.3f\n", tm / tc);
    return 0;
}
