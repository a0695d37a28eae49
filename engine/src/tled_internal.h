/* Private to the TLED and implicit sources. */
#ifndef PARTUS_TLED_INTERNAL_H
#define PARTUS_TLED_INTERNAL_H

#include "partus/tled.h"

void ptu_tled_errf(char *err, size_t errsz, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Fills dmask, dvalue, load and nconstrained from the definition's boundary conditions. */
int ptu_tled_compile_bc(pt_tled_model *m, const pt_tled_def *def, char *err, size_t errsz);

/* Deformation gradient of element e at displacements u (3x3 row-major) and the four corner
 * gradients g (4 x 3). */
void ptu_tled_element_F(const pt_tled_model *m, int e, const double *u, double X[9], double g[4][3]);

/* Element nodal forces fe for displacements u. Call from inside a parallel region (it is an
 * orphaned omp for ending in a barrier); adds the number of inverted elements to *bad
 * (shared, set to 0 before the region). */
void ptu_tled_elements(const pt_tled_model *m, const double *u, double *fe, int *bad);
/* Sum of the element forces on node n, in the fixed slot order. */
void ptu_tled_gather(const pt_tled_model *m, const double *fe, int n, double f[3]);

#endif
