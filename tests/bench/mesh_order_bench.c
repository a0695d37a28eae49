/* The full-resolution pelvic floor's TLED substep in the generator's numbering and renumbered
 * (pt_tetmesh_reorder), alternated in one run on 1 and 2 threads; medians of 15 rounds of 50
 * substeps from rest, each pair side by side. "hot": substeps back to back, the mesh's data left
 * in the caches. "swept": 16 MB written between substeps, as the rest of a scene's step (contact,
 * metrics) moves its own data through the caches. Prints
 *   mesh_order.pelvic_floor_full.substep_us.{generator,renumbered}.{hot,swept}.t{1,2}
 *   mesh_order.pelvic_floor_full.speedup.{hot,swept}.t{1,2}   generator time over renumbered */
#include "anatomy_tissue_kinds.h"
#include "partus/anatomy.h"
#include "partus/tled.h"

#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define ROUNDS 15
#define SUBSTEPS 50
#define SWEEP_BYTES (16u << 20)

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

typedef struct {
    pt_tled_model m;
    pt_tled_state s;
    pt_tled_scratch w;
} tissue;

/* The levator as the labour scenes set it up: selective mass scaling to a 2 ms substep. */
static int tissue_init(tissue *t, const pt_tetmesh *mesh, const int *fixed, int nfixed)
{
    pt_tled_def d = pt_tled_default_def();
    d.fixed = fixed, d.nfixed = nfixed, d.damping = 20, d.safety = 0.7;
    d.target_dt = 0.002, d.mass_scaling = PTT_TLED_MASS_SELECTIVE;
    char err[256];
    if (pt_tled_compile(mesh, &d, &t->m, err, sizeof err) != 0) {
        fprintf(stderr, "mesh_order_bench: %s\n", err);
        return -1;
    }
    if (pt_tled_state_init(&t->m, &t->s) != 0 || pt_tled_scratch_init(&t->m, &t->w, &t->s) != 0) return -1;
    /* a pull of 10 m/s^2 on every node, along the inlet axis */
    for (int n = 0; n < t->m.nnode; n++) t->s.f_ext[3 * n + 1] = -10.0 * t->m.mass[n];
    return 0;
}

/* Mean wall time of one substep over SUBSTEPS from rest; sweep, when given, is written between. */
static double substep_s(tissue *t, int threads, unsigned char *sweep)
{
    omp_set_num_threads(threads);
    size_t n3 = 3 * sizeof(double) * (size_t)t->m.nnode;
    memset(t->s.u, 0, n3);
    memset(t->s.u_prev, 0, n3);
    t->s.h = 0;
    double total = 0;
    for (int k = 0; k < SUBSTEPS; k++) {
        if (sweep) memset(sweep, k, SWEEP_BYTES);
        double t0 = now();
        pt_tled_advance(&t->m, &t->s, &t->w, 0.002);
        total += now() - t0;
    }
    return total / SUBSTEPS;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    char err[256];
    pt_pelvimetry p;
    pt_pelvis pv;
    anat_bones bones;
    pt_tetmesh grid, renumbered;
    int *cand = NULL, ncand = 0;
    if (pt_pelvimetry_preset(PTT_GYNECOID, &p) != 0 || pt_anatomy_pelvis_procedural(&p, &pv, err, sizeof err) != 0 ||
        anat_bones_init(&bones, &pv, err, sizeof err) != 0 ||
        anat_pelvic_floor(&pv, &bones, 1, &grid, &cand, &ncand, err, sizeof err) != 0) {
        fprintf(stderr, "mesh_order_bench: %s\n", err);
        return 1;
    }
    /* the generator's attachment candidates hold both meshes: the same nodes, renumbered */
    int *map = malloc(sizeof(int) * (size_t)grid.nnode), *cand2 = malloc(sizeof(int) * (size_t)(ncand + 1));
    if (!map || !cand2 || pt_tetmesh_alloc(&renumbered, grid.nnode, grid.nelem) != 0) return 1;
    memcpy(renumbered.node, grid.node, 3 * sizeof(double) * (size_t)grid.nnode);
    memcpy(renumbered.elem, grid.elem, 4 * sizeof(int) * (size_t)grid.nelem);
    if (pt_tetmesh_reorder(&renumbered, map) != 0) return 1;
    for (int i = 0; i < ncand; i++) cand2[i] = map[cand[i]];
    tissue a, b;
    unsigned char *sweep = malloc(SWEEP_BYTES);
    if (!sweep || tissue_init(&a, &grid, cand, ncand) != 0 || tissue_init(&b, &renumbered, cand2, ncand) != 0) return 1;
    static const char *const mode[2] = {"hot", "swept"};
    for (int sw = 0; sw < 2; sw++)
        for (int threads = 1; threads <= 2; threads++) {
            double ta[ROUNDS], tb[ROUNDS];
            for (int r = 0; r < ROUNDS; r++) {
                ta[r] = substep_s(&a, threads, sw ? sweep : NULL);
                tb[r] = substep_s(&b, threads, sw ? sweep : NULL);
            }
            qsort(ta, ROUNDS, sizeof *ta, cmp_double);
            qsort(tb, ROUNDS, sizeof *tb, cmp_double);
            double ma = ta[ROUNDS / 2], mb = tb[ROUNDS / 2];
            printf("mesh_order.pelvic_floor_full.substep_us.generator.%s.t%d %.1f\n", mode[sw], threads, 1e6 * ma);
            printf("mesh_order.pelvic_floor_full.substep_us.renumbered.%s.t%d %.1f\n", mode[sw], threads, 1e6 * mb);
            printf("mesh_order.pelvic_floor_full.speedup.%s.t%d %.3f\n", mode[sw], threads, ma / mb);
        }
    return 0;
}
