#include "partus/stiffness.h"

#include <math.h>

double ptu_series_stiffness(const double *k, int n)
{
    if (n <= 0) return 0.0;
    double compliance = 0.0;
    for (int i = 0; i < n; i++) {
        if (!(k[i] > 0)) return 0.0;
        compliance += 1.0 / k[i];
    }
    return 1.0 / compliance;
}

int ptu_log_regression(const double *x, const double *y, int n, double *a, double *b)
{
    if (n < 2) return -1;
    double mx = 0, my = 0;
    for (int i = 0; i < n; i++) {
        if (!(x[i] > 0)) return -1;
        mx += log(x[i]);
        my += y[i];
    }
    mx /= n;
    my /= n;
    double sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        double dx = log(x[i]) - mx;
        sxx += dx * dx;
        sxy += dx * (y[i] - my);
    }
    if (!(sxx > 0)) return -1;
    *a = sxy / sxx;
    *b = my - *a * mx;
    return 0;
}
