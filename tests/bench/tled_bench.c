/* TLED throughput on cube meshes of ~5k, 20k and 80k tetrahedra with 1 and 2 threads, the
 * kernel's arithmetic and memory traffic per element, the fraction of peak reached, the
 * implicit static solve of the 20k cube, the cost of the average nodal pressure element
 * against the linear one on the 20k cube (measured alternately in this run), and the cost of a
 * largest-frequency estimate in substeps of that cube. Prints
 * "dotted.key value" lines. */
#include "partus/tled.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double clock_s(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double now(void) { return clock_s(CLOCK_MONOTONIC); }

typedef struct {
    double wall_rate; /* element updates per second of wall time, best run */
    double cpu_rate;  /* per second of process CPU time (all threads), best run */
    double cpu_share; /* CPU time / (wall time x threads) in the best run: below ~0.9 other load
                       * on the machine took the cores and the wall rates understate the kernel */
} rate;

/* The thesis cube: base fixed, 491 N on the top face. */
static int cube(int n, ptt_tled_element element, pt_tetmesh *mesh, pt_tled_model *m)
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
    def.element = element;
    int rc = pt_tled_compile(mesh, &def, m, err, sizeof err);
    if (rc != 0) fprintf(stderr, "tled_bench: %s\n", err);
    free(fixed);
    free(loads);
    return rc;
}

/* Element updates per second over whole substeps (elements, gather and nodal update). */
static rate throughput(const pt_tled_model *m, int threads)
{
    omp_set_num_threads(threads);
    pt_tled_state s;
    pt_tled_scratch w;
    pt_tled_state_init(m, &s);
    pt_tled_scratch_init(m, &w, &s);
    for (int k = 0; k < 20; k++) pt_tled_advance(m, &s, &w, m->dt_stable);
    /* Best of several short runs: the least disturbed by other load on the machine. */
    int steps = (int)fmax(20, 3e6 / m->nelem);
    rate best = {0, 0, 0};
    for (int rep = 0; rep < 9; rep++) {
        double t0 = now(), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
        for (int k = 0; k < steps; k++) pt_tled_advance(m, &s, &w, m->dt_stable);
        double t = now() - t0, c = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
        double updates = (double)m->nelem * steps;
        if (updates / t > best.wall_rate) {
            best.wall_rate = updates / t;
            best.cpu_share = c / (t * threads);
        }
        best.cpu_rate = fmax(best.cpu_rate, updates / c);
    }
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    return best;
}

/* The CPU time of one largest-frequency estimate as the scenes make it (8 Lanczos steps) over
 * that of one substep, on one thread, the two alternating; the best of each. */
static double estimate_cost(const pt_tled_model *m)
{
    omp_set_num_threads(1);
    pt_tled_state s;
    pt_tled_scratch w;
    pt_tled_state_init(m, &s);
    pt_tled_scratch_init(m, &w, &s);
    double *work = malloc(sizeof(double) * 15 * m->nnode), best_step = INFINITY, best_estimate = INFINITY;
    for (int k = 0; k < 20; k++) pt_tled_advance(m, &s, &w, m->dt_stable);
    for (int rep = 0; rep < 9; rep++) {
        double c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
        for (int k = 0; k < 50; k++) pt_tled_advance(m, &s, &w, m->dt_stable);
        double c1 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
        for (int k = 0; k < 5; k++) pt_tled_max_frequency(m, s.u, w.fe, work, 8);
        double c2 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
        best_step = fmin(best_step, (c1 - c0) / 50);
        best_estimate = fmin(best_estimate, (c2 - c1) / 5);
    }
    free(work);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    return best_estimate / best_step;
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

int main(int argc, char **argv)
{
    (void)argc;
    /* Waiting threads sleep instead of spinning: on a shared machine a spinning thread takes the
     * core from the one it waits for, and two threads then run several times slower than one.
     * The OpenMP runtime reads this at start-up, hence the re-exec. */
    if (!getenv("OMP_WAIT_POLICY")) {
        setenv("OMP_WAIT_POLICY", "passive", 1);
        execv("/proc/self/exe", argv);
    }
    const int cells[3] = {10, 16, 25};
    const char *names[3] = {"5k", "20k", "80k"};
    rate ups[3][2];
    int saved = omp_get_max_threads();
    for (int c = 0; c < 3; c++) {
        pt_tetmesh mesh;
        pt_tled_model m;
        if (cube(cells[c], PTT_TLED_LINEAR, &mesh, &m) != 0) return 1;
        for (int t = 0; t < 2; t++) {
            ups[c][t] = throughput(&m, t + 1);
            printf("tled.elem_updates_per_s.%s.t%d %.0f\n", names[c], t + 1, ups[c][t].wall_rate);
            printf("tled.cpu_share.%s.t%d %.3f\n", names[c], t + 1, ups[c][t].cpu_share);
            if (t == 0) printf("tled.elem_updates_per_cpu_s.%s.t1 %.0f\n", names[c], ups[c][t].cpu_rate);
        }
        if (c == 1) {
            /* Single-thread CPU-time rates, the two elements alternating so that both see the
             * same machine; the best of each. */
            pt_tetmesh mesh_anp;
            pt_tled_model anp;
            if (cube(cells[c], PTT_TLED_ANP, &mesh_anp, &anp) != 0) return 1;
            double lin_rate = ups[c][0].cpu_rate, anp_rate = 0;
            for (int rep = 0; rep < 2; rep++) {
                anp_rate = fmax(anp_rate, throughput(&anp, 1).cpu_rate);
                lin_rate = fmax(lin_rate, throughput(&m, 1).cpu_rate);
            }
            printf("tled.elem_updates_per_cpu_s.20k.anp.t1 %.0f\n", anp_rate);
            printf("tled.anp_cost_ratio %.3f\n", lin_rate / anp_rate);
            pt_tled_model_free(&anp);
            pt_tetmesh_free(&mesh_anp);
            printf("tled.frequency_estimate_substeps.20k %.2f\n", estimate_cost(&m));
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
    /* Counted from tled_forces.c and tled_step.c, per element: deformation gradient 9 differences
     * + 27 mul + 27 add = 63; det 14; cube root (3 Halley steps) and J^-2/3 29; tr C 17; stress
     * factors 10; cof F 27; P = a F + c cof F 27; forces 3 x 18 = 54; gather 12; nodal update 24
     * per node x ~0.2 nodes per element = 5: 258 in all. */
    const double flops = 258;
    /* Bytes that must cross the memory hierarchy per element update: connectivity 16, gradients
     * 72, volume 8, element forces written and read back 192, gather slots 16, plus the nodal
     * arrays (u and u_prev read and written, the rollback copy written, loads, masks, masses:
     * ~ 205 B) times nodes per element (~ 0.2); the gathered displacements (96 B) mostly hit cache. */
    const double bytes = 16 + 72 + 8 + 192 + 16 + 0.2 * 205;
    printf("tled.flops_per_elem %.0f\n", flops);
    printf("tled.bytes_per_elem %.0f\n", bytes);
    /* From the single-thread CPU-time rate of the 20k cube, which other load cannot dilute. */
    printf("tled.peak_fraction %.4f\n", flops * ups[1][0].cpu_rate / peak_flops_one_core());
    printf("tled.speedup_t2 %.3f\n", ups[1][1].wall_rate / ups[1][0].wall_rate);
    printf("tled.cost_ratio_80k_over_5k %.3f\n", ups[0][0].cpu_rate / ups[2][0].cpu_rate);
    return 0;
}
