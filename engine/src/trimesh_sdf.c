/* Signed distance grid of a closed triangle mesh. */
#include "trimesh_sdf.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int ptu_sdf_build(pt_sdf *s, const pt_trimesh *m, const pt_bvh *b, double h, char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    double lo[3], hi[3];
    ptu_trimesh_bounds(m, lo, hi);
    size_t total = 1;
    for (int k = 0; k < 3; k++) {
        s->lo[k] = lo[k] - 2 * h;
        s->n[k] = (int)ceil((hi[k] - lo[k] + 4 * h) / h) + 1;
        total *= (size_t)s->n[k];
    }
    if (!(h > 0) || total > 50u * 1000 * 1000) {
        if (err && errsz) snprintf(err, errsz, "sdf: spacing %g m gives %zu grid points; allowed up to 5e7", h, total);
        return -1;
    }
    s->h = h;
    s->d = malloc(total * sizeof(float));
    if (!s->d) {
        if (err && errsz) snprintf(err, errsz, "sdf: out of memory for %zu grid points", total);
        return -1;
    }
    size_t i = 0;
    for (int z = 0; z < s->n[2]; z++)
        for (int y = 0; y < s->n[1]; y++)
            for (int x = 0; x < s->n[0]; x++, i++) {
                double p[3] = {s->lo[0] + x * h, s->lo[1] + y * h, s->lo[2] + z * h};
                pt_closest c;
                ptu_bvh_closest(b, m, p, INFINITY, &c);
                double side = ptu_v3_dot(ptu_v3_sub(ptu_v3_load(p), ptu_v3_load(c.point)), ptu_v3_load(c.normal));
                s->d[i] = (float)(side < 0 ? -c.dist : c.dist);
            }
    return 0;
}

void ptu_sdf_free(pt_sdf *s)
{
    free(s->d);
    memset(s, 0, sizeof *s);
}

static float at(const pt_sdf *s, int x, int y, int z) { return s->d[((size_t)z * s->n[1] + y) * s->n[0] + x]; }

double ptu_sdf_lower_bound(const pt_sdf *s, const double p[3])
{
    int g[3];
    double off2 = 0;
    for (int k = 0; k < 3; k++) {
        double u = (p[k] - s->lo[k]) / s->h;
        g[k] = (int)floor(u + 0.5);
        if (g[k] < 0 || g[k] >= s->n[k]) return INFINITY;
        double dk = (u - g[k]) * s->h;
        off2 += dk * dk;
    }
    /* float storage rounds by about 1e-7 relative; keep the bound on the safe side. */
    double d = at(s, g[0], g[1], g[2]);
    return d - sqrt(off2) - 1e-6 * fabs(d);
}

double ptu_sdf_sample(const pt_sdf *s, const double p[3])
{
    int g[3];
    double f[3];
    for (int k = 0; k < 3; k++) {
        double u = (p[k] - s->lo[k]) / s->h;
        g[k] = (int)floor(u);
        if (g[k] < 0 || g[k] >= s->n[k] - 1) return INFINITY;
        f[k] = u - g[k];
    }
    double v = 0;
    for (int c = 0; c < 8; c++) {
        int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
        double w = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
        v += w * at(s, g[0] + dx, g[1] + dy, g[2] + dz);
    }
    return v;
}
