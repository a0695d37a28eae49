/* The largest eigenvalue of a symmetric positive 3x3 matrix by power iteration from every axis
 * (the best of the three), a method independent of the engine's closed form. */
#ifndef PARTUS_EIGEN_REFERENCE_H
#define PARTUS_EIGEN_REFERENCE_H

#include <math.h>

static inline double power_largest(const double C[9])
{
    double best = 0;
    for (int start = 0; start < 3; start++) {
        double v[3] = {start == 0, start == 1, start == 2}, l = 0;
        for (int it = 0; it < 2000; it++) {
            double w[3];
            for (int i = 0; i < 3; i++) w[i] = C[3 * i] * v[0] + C[3 * i + 1] * v[1] + C[3 * i + 2] * v[2];
            l = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            if (!(l > 0)) break;
            for (int i = 0; i < 3; i++) v[i] = w[i] / l;
        }
        best = fmax(best, l);
    }
    return best;
}

#endif
