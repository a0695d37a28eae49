/* Renumbering for locality: the same mesh comes back (every element with its corners in their
 * order, every node where it was), its band is no wider than the generator's own lexicographic
 * numbering even from a random one, every component is numbered, and a TLED solution on the
 * renumbered mesh is the original's, node for node, to rounding. */
#include "check.h"
#include "partus/mesh.h"
#include "partus/tled.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pt_tetmesh box(int nx, int ny, int nz, double x0)
{
    pt_tetmesh m;
    char err[256];
    const double lo[3] = {x0, 0, 0}, hi[3] = {x0 + 1, 0.5, 0.25};
    CHECK_MSG(pt_mesh_box(&m, lo, hi, nx, ny, nz, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    return m;
}

static pt_tetmesh copy(const pt_tetmesh *m)
{
    pt_tetmesh c;
    CHECK(pt_tetmesh_alloc(&c, m->nnode, m->nelem) == 0);
    memcpy(c.node, m->node, 3 * sizeof(double) * (size_t)m->nnode);
    memcpy(c.elem, m->elem, 4 * sizeof(int) * (size_t)m->nelem);
    return c;
}

/* The widest index gap between two corners of one element. */
static int bandwidth(const pt_tetmesh *m)
{
    int w = 0;
    for (int e = 0; e < m->nelem; e++)
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++) {
                int gap = abs(m->elem[4 * e + a] - m->elem[4 * e + b]);
                if (gap > w) w = gap;
            }
    return w;
}

/* A random numbering of nodes and elements (a fixed seed), corners kept in their order. */
static void shuffle(pt_tetmesh *m, unsigned seed)
{
    srand(seed);
    int *p = malloc(sizeof(int) * (size_t)m->nnode);
    for (int i = 0; i < m->nnode; i++) p[i] = i;
    for (int i = m->nnode - 1; i > 0; i--) {
        int j = rand() % (i + 1), t = p[i];
        p[i] = p[j], p[j] = t;
    }
    pt_tetmesh c = copy(m);
    for (int n = 0; n < m->nnode; n++) memcpy(m->node + 3 * p[n], c.node + 3 * n, 3 * sizeof(double));
    for (int e = m->nelem - 1; e > 0; e--) {
        int j = rand() % (e + 1);
        int t[4];
        memcpy(t, c.elem + 4 * e, sizeof t);
        memcpy(c.elem + 4 * e, c.elem + 4 * j, sizeof t);
        memcpy(c.elem + 4 * j, t, sizeof t);
    }
    for (int k = 0; k < 4 * m->nelem; k++) m->elem[k] = p[c.elem[k]];
    pt_tetmesh_free(&c);
    free(p);
}

static int quad_cmp(const void *a, const void *b) { return memcmp(a, b, 4 * sizeof(int)); }

/* m, renumbered by new_of_old, against its original o: a permutation, the nodes moved with their
 * numbers, the same elements with their corners in order, sorted by lowest corner. */
static void check_same_mesh(const pt_tetmesh *o, const pt_tetmesh *m, const int *new_of_old)
{
    CHECK_EQ_INT(m->nnode, o->nnode);
    CHECK_EQ_INT(m->nelem, o->nelem);
    int *hit = calloc((size_t)o->nnode, sizeof *hit), bad = 0;
    for (int n = 0; n < o->nnode; n++) {
        int v = new_of_old[n];
        if (v < 0 || v >= o->nnode || hit[v]++) {
            bad++;
            continue;
        }
        bad += memcmp(m->node + 3 * v, o->node + 3 * n, 3 * sizeof(double)) != 0;
    }
    CHECK_EQ_INT(bad, 0);
    int *a = malloc(4 * sizeof(int) * (size_t)o->nelem), *b = malloc(4 * sizeof(int) * (size_t)o->nelem);
    for (int k = 0; k < 4 * o->nelem; k++) a[k] = new_of_old[o->elem[k]];
    memcpy(b, m->elem, 4 * sizeof(int) * (size_t)o->nelem);
    qsort(a, (size_t)o->nelem, 4 * sizeof(int), quad_cmp);
    qsort(b, (size_t)o->nelem, 4 * sizeof(int), quad_cmp);
    CHECK(memcmp(a, b, 4 * sizeof(int) * (size_t)o->nelem) == 0);
    int sorted = 1, prev = -1;
    for (int e = 0; e < m->nelem; e++) {
        const int *c = m->elem + 4 * e;
        int lo = c[0];
        for (int k = 1; k < 4; k++) lo = c[k] < lo ? c[k] : lo;
        sorted &= lo >= prev;
        prev = lo;
    }
    CHECK(sorted);
    char err[256];
    CHECK_MSG(pt_tetmesh_check(m, 1e-6, err, sizeof err) == 0, "%s", err);
    free(hit);
    free(a);
    free(b);
}

static void a_random_numbering_gets_a_narrow_band(void)
{
    pt_tetmesh lex = box(16, 8, 4, 0), m = box(16, 8, 4, 0);
    shuffle(&m, 7);
    pt_tetmesh o = copy(&m);
    int *map = malloc(sizeof(int) * (size_t)m.nnode);
    CHECK(pt_tetmesh_reorder(&m, map) == 0);
    check_same_mesh(&o, &m, map);
    /* The generator numbers x fastest, then y, then z: a band of one x-y layer and a row. */
    int wl = bandwidth(&lex), wr = bandwidth(&m), ws = bandwidth(&o);
    CHECK_MSG(wr <= wl, "renumbered band %d, the generator's %d, shuffled %d", wr, wl, ws);
    printf("band: renumbered %d, generator %d, shuffled %d\n", wr, wl, ws);
    CHECK_MSG(ws > 5 * wr, "renumbered band %d, shuffled %d", wr, ws);
    pt_tetmesh_free(&lex);
    pt_tetmesh_free(&m);
    pt_tetmesh_free(&o);
    free(map);
}

static void every_component_is_numbered(void)
{
    pt_tetmesh a = box(3, 2, 2, 0), b = box(2, 2, 1, 5), m;
    CHECK(pt_tetmesh_alloc(&m, a.nnode + b.nnode, a.nelem + b.nelem) == 0);
    memcpy(m.node, a.node, 3 * sizeof(double) * (size_t)a.nnode);
    memcpy(m.node + 3 * a.nnode, b.node, 3 * sizeof(double) * (size_t)b.nnode);
    memcpy(m.elem, a.elem, 4 * sizeof(int) * (size_t)a.nelem);
    for (int k = 0; k < 4 * b.nelem; k++) m.elem[4 * a.nelem + k] = b.elem[k] + a.nnode;
    shuffle(&m, 3);
    pt_tetmesh o = copy(&m);
    int *map = malloc(sizeof(int) * (size_t)m.nnode);
    CHECK(pt_tetmesh_reorder(&m, map) == 0);
    check_same_mesh(&o, &m, map);
    pt_tetmesh_free(&a);
    pt_tetmesh_free(&b);
    pt_tetmesh_free(&m);
    pt_tetmesh_free(&o);
    free(map);
}

/* A block fixed at its base under a load on its top, 400 explicit steps. */
static void solve(const pt_tetmesh *mesh, double *u)
{
    int *fixed = malloc(sizeof(int) * (size_t)mesh->nnode), nf = 0, nl = 0;
    pt_tled_nodal_load *loads = malloc(sizeof *loads * (size_t)mesh->nnode);
    for (int n = 0; n < mesh->nnode; n++) {
        const double *x = mesh->node + 3 * n;
        if (x[2] == 0) fixed[nf++] = n;
        if (x[2] == 0.25) loads[nl++] = (pt_tled_nodal_load){n, {x[0] - 0.5, 0, -1.0}};
    }
    pt_tled_def def = pt_tled_default_def();
    def.fixed = fixed, def.nfixed = nf, def.loads = loads, def.nloads = nl, def.damping = 30;
    pt_tled_model m;
    pt_tled_state s;
    pt_tled_scratch w;
    char err[256];
    CHECK_MSG(pt_tled_compile(mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    for (int k = 0; k < 400; k++) CHECK(pt_tled_advance(&m, &s, &w, 1e-3) == 0);
    memcpy(u, s.u, 3 * sizeof(double) * (size_t)mesh->nnode);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    free(fixed);
    free(loads);
}

static void a_tled_solution_is_unchanged(void)
{
    pt_tetmesh o = box(8, 4, 2, 0), m = copy(&o);
    int *map = malloc(sizeof(int) * (size_t)m.nnode);
    CHECK(pt_tetmesh_reorder(&m, map) == 0);
    double *uo = malloc(3 * sizeof(double) * (size_t)o.nnode), *um = malloc(3 * sizeof(double) * (size_t)o.nnode);
    solve(&o, uo);
    solve(&m, um);
    double umax = 0, dmax = 0;
    for (int n = 0; n < o.nnode; n++)
        for (int i = 0; i < 3; i++) {
            umax = fmax(umax, fabs(uo[3 * n + i]));
            dmax = fmax(dmax, fabs(uo[3 * n + i] - um[3 * map[n] + i]));
        }
    /* The gather sums each node's elements in another order: rounding, not physics. */
    CHECK_MSG(umax > 1e-6, "the block moved %g m", umax);
    CHECK_MSG(dmax <= 1e-9 * umax, "largest difference %g m of %g m", dmax, umax);
    pt_tetmesh_free(&o);
    pt_tetmesh_free(&m);
    free(map);
    free(uo);
    free(um);
}

CHECK_MAIN("mesh_order", CASE(a_random_numbering_gets_a_narrow_band), CASE(every_component_is_numbered),
           CASE(a_tled_solution_is_unchanged))
