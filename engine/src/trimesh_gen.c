/* Procedural collision meshes: a flat grid, an ellipsoid and a pelvis-like funnel. */
#include "trimesh.h"

#include <stdlib.h>

typedef struct { double *v; int *t; int nv, nt; } builder;

static int builder_alloc(builder *b, int nv, int nt)
{
    b->v = malloc((size_t)nv * 3 * sizeof(double));
    b->t = malloc((size_t)nt * 3 * sizeof(int));
    b->nv = b->nt = 0;
    return b->v && b->t ? 0 : -1;
}

static int add_vert(builder *b, double x, double y, double z)
{
    b->v[3 * b->nv] = x;
    b->v[3 * b->nv + 1] = y;
    b->v[3 * b->nv + 2] = z;
    return b->nv++;
}

static void add_tri(builder *b, int i, int j, int k)
{
    b->t[3 * b->nt] = i;
    b->t[3 * b->nt + 1] = j;
    b->t[3 * b->nt + 2] = k;
    b->nt++;
}

/* Two triangles a-b-c and a-c-d; counter-clockwise a-b-c-d seen from outside. */
static void add_quad(builder *b, int a, int bb, int c, int d)
{
    add_tri(b, a, bb, c);
    add_tri(b, a, c, d);
}

static int finish(builder *b, pt_trimesh *m)
{
    int rc = ptu_trimesh_init(m, b->v, b->nv, b->t, b->nt, PT_TRIMESH_ACTIVE_EDGE_ANGLE, NULL, 0);
    free(b->v);
    free(b->t);
    return rc;
}

int ptu_trimesh_grid(pt_trimesh *m, int nx, int nz, double sx, double sz)
{
    builder b;
    if (nx < 1 || nz < 1 || builder_alloc(&b, (nx + 1) * (nz + 1), 2 * nx * nz) < 0) return -1;
    for (int i = 0; i <= nx; i++)
        for (int j = 0; j <= nz; j++) add_vert(&b, sx * ((double)i / nx - 0.5), 0, sz * ((double)j / nz - 0.5));
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < nz; j++) {
            int a = i * (nz + 1) + j;
            add_quad(&b, a, a + 1, a + nz + 2, a + nz + 1);
        }
    return finish(&b, m);
}

int ptu_trimesh_ellipsoid(pt_trimesh *m, double a, double bb, double c, int nseg, int nring)
{
    builder b;
    if (nseg < 3 || nring < 2 || builder_alloc(&b, 2 + nseg * (nring - 1), 2 * nseg * (nring - 1)) < 0) return -1;
    int north = add_vert(&b, 0, bb, 0);
    for (int j = 1; j < nring; j++) {
        double phi = PT_PI * j / nring;
        for (int i = 0; i < nseg; i++) {
            double th = 2 * PT_PI * i / nseg;
            add_vert(&b, a * sin(phi) * cos(th), bb * cos(phi), c * sin(phi) * sin(th));
        }
    }
    int south = add_vert(&b, 0, -bb, 0);
#define RING(j, i) (1 + ((j) - 1) * nseg + ((i) % nseg))
    for (int i = 0; i < nseg; i++) add_tri(&b, north, RING(1, i + 1), RING(1, i));
    for (int j = 1; j < nring - 1; j++)
        for (int i = 0; i < nseg; i++) add_quad(&b, RING(j, i), RING(j, i + 1), RING(j + 1, i + 1), RING(j + 1, i));
    for (int i = 0; i < nseg; i++) add_tri(&b, RING(nring - 1, i), RING(nring - 1, i + 1), south);
#undef RING
    return finish(&b, m);
}

int ptu_trimesh_funnel(pt_trimesh *m, double r_top, double r_bottom, double h, double wall, int nseg, int nring)
{
    builder b;
    if (nseg < 3 || nring < 1 || !(wall > 0) || !(r_top > 0) || !(r_bottom > 0) ||
        builder_alloc(&b, 2 * nseg * (nring + 1), 4 * nseg * nring + 4 * nseg) < 0)
        return -1;
    for (int side = 0; side < 2; side++)
        for (int j = 0; j <= nring; j++) {
            double s = (double)j / nring;
            double r = r_top + (r_bottom - r_top) * s + side * wall;
            for (int i = 0; i < nseg; i++) {
                double th = 2 * PT_PI * i / nseg;
                add_vert(&b, r * cos(th), h * (0.5 - s), r * sin(th));
            }
        }
#define IN(j, i) ((j) * nseg + ((i) % nseg))
#define OUT(j, i) ((nring + 1) * nseg + (j) * nseg + ((i) % nseg))
    for (int j = 0; j < nring; j++)
        for (int i = 0; i < nseg; i++) {
            add_quad(&b, IN(j, i), IN(j + 1, i), IN(j + 1, i + 1), IN(j, i + 1));
            add_quad(&b, OUT(j, i), OUT(j, i + 1), OUT(j + 1, i + 1), OUT(j + 1, i));
        }
    for (int i = 0; i < nseg; i++) {
        add_quad(&b, IN(0, i), IN(0, i + 1), OUT(0, i + 1), OUT(0, i));
        add_quad(&b, IN(nring, i), OUT(nring, i), OUT(nring, i + 1), IN(nring, i + 1));
    }
#undef IN
#undef OUT
    return finish(&b, m);
}
