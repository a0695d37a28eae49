/* Energy conservation: with damping off and no loads, a block with its base fixed is released
 * from a smooth initial deformation; kinetic plus strain energy stays within 0.1% of the
 * initial strain energy over 10,000 steps at the default stable step.
 * Energy at step n: W(u[n]) + 1/2 v M v with the centred velocity v = (u[n+1] - u[n-1]) / 2h,
 * minus 1/8 sum m (u[n+1] - 2u[n] + u[n-1])^2 / h^2. The last term is the O(h^2) difference between
 * this measure and the quantity central differences conserve exactly on a linear system
 * (1/2 v+ M v+ + 1/2 u[n] K u[n+1]); without it the measure itself oscillates by (omega h)^2/4
 * in every mode, which says nothing about the solver. */
#include "check.h"
#include "partus/tled.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void energy_is_conserved(void)
{
    pt_tetmesh mesh;
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {0.2, 0.6, 0.2};
    CHECK_MSG(pt_mesh_box(&mesh, lo, hi, 3, 8, 3, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    int *fixed = malloc(sizeof(int) * mesh.nnode), nf = 0;
    for (int n = 0; n < mesh.nnode; n++)
        if (mesh.node[3 * n + 1] == 0) fixed[nf++] = n;
    pt_tled_def def = pt_tled_default_def();
    def.fixed = fixed, def.nfixed = nf;
    pt_tled_model m;
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    /* A sheared block at rest: u = (0.02 L (y/L)^2, 0, 0), volume-preserving (J = 1), shear up to 4%. */
    for (int n = 0; n < m.nnode; n++) {
        double y = m.x0[3 * n + 1] / 0.6;
        s.u[3 * n] = s.u_prev[3 * n] = 0.02 * y * y * 0.6;
    }
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    double e0 = pt_tled_strain_energy(&m, s.u);
    CHECK(e0 > 0);
    size_t bytes = sizeof(double) * 3 * m.nnode;
    double *older = malloc(bytes);
    memcpy(older, s.u, bytes);
    double h = m.dt_stable, worst = 0, kmax = 0;
    const int nsteps = 10000;
    for (int k = 0; k < nsteps; k++) {
        /* older = u[n-1]; after the advance s.u_prev = u[n], s.u = u[n+1] */
        CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, h), 0);
        double kin = 0;
        for (int n = 0; n < m.nnode; n++)
            for (int i = 0; i < 3; i++) {
                double v = (s.u[3 * n + i] - older[3 * n + i]) / (2 * h);
                double d2 = s.u[3 * n + i] - 2 * s.u_prev[3 * n + i] + older[3 * n + i];
                kin += 0.5 * m.mass[n] * v * v - 0.125 * m.mass[n] * d2 * d2 / (h * h);
            }
        double e = kin + pt_tled_strain_energy(&m, s.u_prev);
        worst = fmax(worst, fabs(e - e0) / e0);
        kmax = fmax(kmax, kin);
        memcpy(older, s.u_prev, bytes);
    }
    printf("energy: initial %.6g J, kinetic up to %.6g J, largest relative change %.3g over %d steps of %.3g s\n", e0,
           kmax, worst, nsteps, h);
    /* The energy did move between strain and kinetic. */
    CHECK(kmax > 0.5 * e0);
    CHECK_MSG(worst < 1e-3, "energy changed by %g of its initial value", worst);
    CHECK_EQ_INT(s.warnings, 0);
    free(older);
    free(fixed);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

CHECK_MAIN("tled_energy", CASE(energy_is_conserved))
