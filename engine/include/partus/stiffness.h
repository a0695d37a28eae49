/* Stiffness arithmetic used to derive the neck models' values from the cervical-spine data
 * (thesis 3.2.2 and 3.3.6-3.3.7). */
#ifndef PARTUS_STIFFNESS_H
#define PARTUS_STIFFNESS_H

/* Equivalent stiffness of n springs in series, 1/k = sum 1/k_i (eq. 3.21). A zero stiffness
 * gives zero; n = 0 gives 0. */
double ptu_series_stiffness(const double *k, int n);

/* Least-squares fit of y = a ln(x) + b over n points (x > 0). Returns 0, or -1 when fewer
 * than two distinct x are given or an x is not positive. */
int ptu_log_regression(const double *x, const double *y, int n, double *a, double *b);

#endif
