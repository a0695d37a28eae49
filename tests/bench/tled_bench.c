/* TLED throughput on cube meshes of ~5k, 20k and 80k tetrahedra with 1 and 2 threads, the
 * kernel's arithmetic and memory traffic per element, the fraction of peak reached, and the
 * implicit static solve of the 20k cube. Prints "dotted.key value" lines. */
#include "partus/tled.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* The thesis cube: base fixed, 491 N on the top face. */
static int cube(int n, pt_tetmesh *mesh, pt_tled_model *m)
{
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    if (pt_mesh_box(mesh, lo, hi, n, n, n, PTT_SPLIT5, err, sizeof err) != 0) return -1;
    int *fixed = malloc(sizeof(int) * mesh->nnode), nf = 0;
    pt_tled_nodal_load *loads = malloc(sizeof *loads * mesh->nnode);
    int nl = 0, ntop = (n + 1) * (n + 1);
    for (int k = 0; k < mesh->nnode; k++) {
        if (mesh->node[3 * k + 1] == 0) fixed[nf++] = k;
        if (mesh->node[3 * k + 1] == 1) loads[nl++] = (pt_tled_nodal_load){k, {0, -491.0 / ntop, 0}};
    }
    pt_tled_def def = pt_tled_default_def();
    def.fixed = fixed, def.nfixed = nf, def.loads = loads, def.nloads = nl, def.damping = 25;
    int rc = pt_tled_compile(mesh, &def, m, err, sizeof err);
    if (rc != 0) fprintf(stderr, "tled_bench: %s\n", err);
    free(fixed);
    free(loads);
    return rc;
}

/* Element updates per second over whole substeps (elements, gather and nodal update). */
static double throughput(const pt_tled_model *m, int threads)
{
    omp_set_num_threads(threads);
    pt_tled_state s;
    pt_tled_scratch w;
    pt_tled_state_init(m, &s);
    pt_tled_scratch_init(m, &w, &s);
    for (int k = 0; k < 20; k++) pt_tled_advance(m, &s, &w, m->dt_stable);
    int steps = (int)fmax(50, 1.5e7 / m->nelem);
    double best = 0;
    for (int rep = 0; rep < 3; rep++) {
        double t0 = now();
        for (int k = 0; k < steps; k++) pt_tled_advance(m, &s, &w, m->dt_stable);
        double t = now() - t0;
        best = fmax(best, (double)m->nelem * steps / t);
    }
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    return best;
}

/* Peak double-precision rate of one core: clock x vector lanes x 2 FMA pipes x 2 flops. The
 * clock is the "cpu MHz" of /proc/cpuinfo; lanes are 8 with AVX-512, 4 with AVX2, else 2. */
static double peak_flops_one_core(void)
{
    double mhz = 0;
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[512];
    while (f && fgets(line, sizeof line, f))
        if (sscanf(line, "cpu MHz : %lf", &mhz) == 1) break;
    if (f) fclose(f);
    if (!(mhz > 0)) mhz = 2000;
    __builtin_cpu_init();
    int lanes = __builtin_cpu_supports("avx512f") ? 8 : __builtin_cpu_supports("avx2") ? 4 : 2;
    return mhz * 1e6 * lanes * 2 * 2;
}

int main(void)
{
    const int cells[3] = {10, 16, 25};
    const char *names[3] = {"5k", "20k", "80k"};
    double ups[3][2];
    int saved = omp_get_max_threads();
    for (int c = 0; c < 3; c++) {
        pt_tetmesh mesh;
        pt_tled_model m;
        if (cube(cells[c], &mesh, &m) != 0) return 1;
        for (int t = 0; t < 2; t++) {
            ups[c][t] = throughput(&m, t + 1);
            printf("tled.elem_updates_per_s.%s.t%d %.0f\n", names[c], t + 1, ups[c][t]);
        }
        if (c == 1) {
            omp_set_num_threads(saved);
            char err[256];
            double t0 = now();
            pt_implicit *im = pt_implicit_create(&m, err, sizeof err);
            pt_tled_state s;
            pt_tled_state_init(&m, &s);
            int rc = im ? pt_implicit_static(&m, im, &s, NULL, NULL, err, sizeof err) : -1;
            double t = now() - t0;
            if (rc != 0) fprintf(stderr, "tled_bench: %s\n", err);
            else printf("tled.implicit_solve_s.20k %.4f\n", t);
            pt_tled_state_free(&s);
            pt_implicit_free(im);
        }
        pt_tled_model_free(&m);
        pt_tetmesh_free(&mesh);
    }
    /* Counted from tled_forces.c, per element: deformation gradient 3 x 3 differences + 27 mul
     * + 27 add = 63; det 14; cube root 3 x 9 + 5 = 32; C 30; C^-1 19 + 2; stress 14; P = X S 45;
     * forces 3 x 15 + 9 = 54; gather 12 adds; update ~ 0.2 nodes x 3 x 8 = 5: 290 in all. */
    const double flops = 290;
    /* Bytes that must cross the memory hierarchy per element update: connectivity 16, gradients
     * 72, volume 8, element forces written and read back 192, gather slots 16, plus the nodal
     * arrays (u, u_prev, f_int and the rollback copy read and written, loads, masks, masses:
     * ~ 230 B) times nodes per element (~ 0.2); the gathered displacements (96 B) mostly hit cache. */
    const double bytes = 16 + 72 + 8 + 192 + 16 + 0.2 * 230;
    printf("tled.flops_per_elem %.0f\n", flops);
    printf("tled.bytes_per_elem %.0f\n", bytes);
    printf("tled.peak_fraction %.4f\n", flops * ups[1][0] / peak_flops_one_core());
    printf("tled.speedup_t2 %.3f\n", ups[1][1] / ups[1][0]);
    printf("tled.cost_ratio_80k_over_5k %.3f\n", ups[0][0] / ups[2][0]);
    return 0;
}
