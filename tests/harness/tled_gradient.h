/* The largest difference between internal forces f and the central-difference gradient of
 * pt_tled_strain_energy at u (step 1e-7 m), over all degrees of freedom. u is restored. */
#ifndef PARTUS_TLED_GRADIENT_H
#define PARTUS_TLED_GRADIENT_H

#include "partus/tled.h"

#include <math.h>

static inline double tled_energy_gradient_error(const pt_tled_model *m, double *u, const double *f)
{
    double err = 0;
    for (int k = 0; k < 3 * m->nnode; k++) {
        double h = 1e-7, keep = u[k];
        u[k] = keep + h;
        double wp = pt_tled_strain_energy(m, u);
        u[k] = keep - h;
        double wm = pt_tled_strain_energy(m, u);
        u[k] = keep;
        err = fmax(err, fabs((wp - wm) / (2 * h) - f[k]));
    }
    return err;
}

#endif
