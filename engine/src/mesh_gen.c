/* Structured tetrahedral meshes: a grid of hexahedral cells, each split into 5 or 6 tetrahedra
 * so that neighbouring cells share face diagonals (the mesh is conforming). */
#include "partus/mesh.h"
#include "mesh_util.h"

#include <math.h>
#include <string.h>

/* Corner c of a cell: bit 0 = +x, bit 1 = +y, bit 2 = +z. */
static const int split6[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
/* Even cells: corner tetrahedra at the odd corners around the even central one; odd cells mirror. */
static const int split5_even[5][4] = {{0, 3, 5, 6}, {1, 0, 3, 5}, {2, 0, 3, 6}, {4, 0, 5, 6}, {7, 3, 5, 6}};
static const int split5_odd[5][4] = {{1, 2, 4, 7}, {0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}};

static int split_grid(pt_tetmesh *m, int nx, int ny, int nz, ptt_split split, char *err, size_t errsz)
{
    int per = split == PTT_SPLIT6 ? 6 : 5;
    int k0 = 0;
    for (int k = 0; k < nz; k++) {
        for (int j = 0; j < ny; j++) {
            for (int i = 0; i < nx; i++) {
                int corner[8];
                for (int c = 0; c < 8; c++) {
                    int ii = i + (c & 1), jj = j + ((c >> 1) & 1), kk = k + ((c >> 2) & 1);
                    corner[c] = ii + (nx + 1) * (jj + (ny + 1) * kk);
                }
                const int(*tab)[4] = split == PTT_SPLIT6 ? split6 : ((i + j + k) % 2 ? split5_odd : split5_even);
                for (int t = 0; t < per; t++) {
                    int *e = m->elem + 4 * (k0 + t);
                    for (int a = 0; a < 4; a++) e[a] = corner[tab[t][a]];
                    double v = pt_tet_signed_volume(m->node + 3 * e[0], m->node + 3 * e[1], m->node + 3 * e[2],
                                                    m->node + 3 * e[3]);
                    if (v < 0) {
                        int s = e[1];
                        e[1] = e[2];
                        e[2] = s;
                    }
                }
                k0 += per;
            }
        }
    }
    return pt_tetmesh_check(m, 1e-9, err, errsz);
}

static int alloc_grid(pt_tetmesh *out, int nx, int ny, int nz, ptt_split split, char *err, size_t errsz)
{
    if (nx < 1 || ny < 1 || nz < 1 || (split != PTT_SPLIT5 && split != PTT_SPLIT6)) {
        ptu_mesh_errf(err, errsz, "mesh generator: needs at least one cell per direction and a split of 5 or 6");
        return -1;
    }
    double nn = (double)(nx + 1) * (ny + 1) * (nz + 1), ne = (double)nx * ny * nz * split;
    if (nn > PT_MESH_MAX_NODES || ne > PT_MESH_MAX_ELEMS ||
        pt_tetmesh_alloc(out, (int)nn, (int)ne) != 0) {
        ptu_mesh_errf(err, errsz, "mesh generator: %.0f nodes, %.0f elements is too large", nn, ne);
        return -1;
    }
    return 0;
}

int pt_mesh_box(pt_tetmesh *out, const double lo[3], const double hi[3], int nx, int ny, int nz,
                ptt_split split, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < 3; i++) {
        if (!(hi[i] > lo[i])) {
            ptu_mesh_errf(err, errsz, "mesh box: hi[%d] = %g must exceed lo[%d] = %g", i, hi[i], i, lo[i]);
            return -1;
        }
    }
    if (alloc_grid(out, nx, ny, nz, split, err, errsz) != 0) return -1;
    int n[3] = {nx, ny, nz};
    for (int k = 0; k <= nz; k++) {
        for (int j = 0; j <= ny; j++) {
            for (int i = 0; i <= nx; i++) {
                int idx[3] = {i, j, k};
                double *p = out->node + 3 * (i + (nx + 1) * (j + (ny + 1) * k));
                /* The last layer is set to hi exactly so faces are flat to the bit. */
                for (int c = 0; c < 3; c++)
                    p[c] = idx[c] == n[c] ? hi[c] : lo[c] + (hi[c] - lo[c]) * idx[c] / n[c];
            }
        }
    }
    if (split_grid(out, nx, ny, nz, split, err, errsz) != 0) {
        pt_tetmesh_free(out);
        return -1;
    }
    return 0;
}

int pt_mesh_sheet(pt_tetmesh *out, ptf_surface surface, void *user, int nu, int nv, int nlayer,
                  double thickness, ptt_split split, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    if (!surface || !(thickness > 0)) {
        ptu_mesh_errf(err, errsz, "mesh sheet: needs a surface function and a positive thickness (got %g)", thickness);
        return -1;
    }
    if (alloc_grid(out, nu, nv, nlayer, split, err, errsz) != 0) return -1;
    for (int j = 0; j <= nv; j++) {
        for (int i = 0; i <= nu; i++) {
            double u = (double)i / nu, v = (double)j / nv, p[3], pu[3], pv[3], q[3];
            /* Normal from central differences of the parametrisation (one-sided at the edges). */
            double du = 0.5 / nu, dv = 0.5 / nv;
            double u0 = fmax(0, u - du), u1 = fmin(1, u + du), v0 = fmax(0, v - dv), v1 = fmin(1, v + dv);
            surface(u, v, user, p);
            surface(u1, v, user, pu);
            surface(u0, v, user, q);
            for (int c = 0; c < 3; c++) pu[c] -= q[c];
            surface(u, v1, user, pv);
            surface(u, v0, user, q);
            for (int c = 0; c < 3; c++) pv[c] -= q[c];
            double nrm[3] = {pu[1] * pv[2] - pu[2] * pv[1], pu[2] * pv[0] - pu[0] * pv[2], pu[0] * pv[1] - pu[1] * pv[0]};
            double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
            if (!(len > 0) || !isfinite(p[0] + p[1] + p[2])) {
                ptu_mesh_errf(err, errsz, "mesh sheet: the surface is degenerate at u = %g, v = %g", u, v);
                pt_tetmesh_free(out);
                return -1;
            }
            for (int k = 0; k <= nlayer; k++) {
                double off = thickness * ((double)k / nlayer - 0.5) / len;
                double *x = out->node + 3 * (i + (nu + 1) * (j + (nv + 1) * k));
                for (int c = 0; c < 3; c++) x[c] = p[c] + off * nrm[c];
            }
        }
    }
    if (split_grid(out, nu, nv, nlayer, split, err, errsz) != 0) {
        pt_tetmesh_free(out);
        return -1;
    }
    return 0;
}
