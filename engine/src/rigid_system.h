/* The linearly implicit rigid-body step. Force elements add their force at the current state
 * and, for stiff or strongly damped ones, their stiffness K = -df/dx and damping D = -df/dv;
 * the step then solves (M + h D + h^2 K) dv = h (f - h K v) for the velocity change of every
 * moving body (6 unknowns each: linear, then angular, world frame). Damping and stiffness so
 * treated stay stable at any time step. */
#ifndef PARTUS_RIGID_SYSTEM_H
#define PARTUS_RIGID_SYSTEM_H

#include "partus/model.h"
#include "partus/data.h"

typedef struct {
    const pt_model *m;
    pt_data *d;
    double h;       /* time step, s */
    int n;          /* 6 * nfree */
    double *A;      /* n x n, row-major */
    double *rhs;    /* n */
} rigid_system;

/* Arena bytes rigid_system_begin takes for models like m. */
size_t rigid_system_bytes(const pt_model *m);

/* Takes the system from the arena and fills A with the mass matrix, rhs with zero. */
void rigid_system_begin(rigid_system *s, const pt_model *m, pt_data *d, double h);

/* A force (N) through the centre of mass and a torque (N m), world frame. */
void rigid_system_wrench(rigid_system *s, int body, pt_vec3 force, pt_vec3 torque);

/* A force (N) at a world point (m). */
void rigid_system_force_at(rigid_system *s, int body, pt_vec3 point, pt_vec3 force);

/* Linearisation of a force between point ra on body a and point rb on body b (offsets from
 * each centre of mass, world; the force acts on b, its reaction on a; either body may be
 * fixed, or -1 for the ground): K and D are 3x3 world matrices acting on the relative
 * velocity (v_b + w_b x rb) - (v_a + w_a x ra). */
void rigid_system_point_coupling(rigid_system *s, int a, pt_vec3 ra, int b, pt_vec3 rb,
                                 pt_mat3 K, pt_mat3 D);

/* Linearisation of a torque between bodies a and b acting on w_b - w_a. */
void rigid_system_angular_coupling(rigid_system *s, int a, int b, pt_mat3 K, pt_mat3 D);

/* A point mass (kg) at offset r (world, from the centre of mass) that moves with the body during
 * the step: it adds to the body's inertia and to nothing else (tissue nodes pressed on it). */
void rigid_system_carried_mass(rigid_system *s, int body, pt_vec3 r, double mass);

/* Solves for the new velocities and advances positions and orientations by h.
 * Returns -1 when the matrix is not positive definite (the state is left unchanged). */
int rigid_system_solve(rigid_system *s);

#endif
