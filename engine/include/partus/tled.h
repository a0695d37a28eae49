/* Soft tissue by Total Lagrangian Explicit Dynamics (Miller et al. 2007; thesis 4.5):
 * linear tetrahedra, compressible Neo-Hookean material, central differences with
 * mass-proportional damping, OpenMP over elements with a fixed-order nodal gather so that
 * results are bit-identical for any thread count.
 *
 * Three parts, kept apart so that an engine can embed them (model in pt_model, state and
 * scratch in pt_data):
 *   pt_tled_model   immutable after pt_tled_compile: mesh, per-element shape-function
 *                   derivatives and volumes, lumped masses, boundary conditions, time steps;
 *   pt_tled_state   the integration state: displacements at t and t - h, inputs, counters;
 *   pt_tled_scratch preallocated work arrays; pt_tled_advance allocates nothing.
 * Units are SI throughout (m, kg, s, N, Pa).
 *
 * Embedding in an engine: the integration state is u, u_prev (nnode x 3 each) plus h, time,
 * steps, warnings and load_scale; f_ext is an input written before each advance (contact
 * reactions), and everything in pt_tled_scratch is recomputable. A snapshot is therefore a copy
 * of the state fields; after a restore the next advance re-validates the state and refreshes the
 * rollback copy. Contact by node projection writes s->u (and s->u_prev to keep the velocity)
 * between advances; tissue reaction forces on a rigid body are -f_ext of the projected nodes. */
#ifndef PARTUS_TLED_H
#define PARTUS_TLED_H

#include <stddef.h>

#include "partus/mesh.h"

typedef struct {
    double density; /* rho, kg/m^3 */
    double bulk;    /* K, Pa */
    double shear;   /* G = mu, Pa */
} pt_tled_material;

/* Holds the components of one node selected by mask (bit 0 x, bit 1 y, bit 2 z) at disp
 * (m, scaled by pt_tled_state.load_scale). */
typedef struct {
    int node;
    int mask;
    double disp[3];
} pt_tled_dirichlet;

/* A force on one node, N (scaled by load_scale). */
typedef struct {
    int node;
    double force[3];
} pt_tled_nodal_load;

/* A traction on the triangle of mesh nodes (node[0..2]), Pa per reference area, fixed in
 * direction (a dead load); distributed equally to its three nodes. */
typedef struct {
    int node[3];
    double traction[3];
} pt_tled_surface_load;

/* The element formulation. Linear tetrahedra lock as the material nears incompressibility
 * (every element must keep its own volume); the average nodal pressure tetrahedron (Bonet and
 * Burton 1998; Joldes, Wittek and Miller 2009) measures the volume change per node instead:
 * the volumetric energy is sum over nodes of V_n K/2 (J_n - 1)^2, J_n the volume ratio of the
 * quarter-elements around node n, so an element's pressure is the mean of its four nodal
 * pressures K (J_n - 1). The deviatoric part is the linear element's. Exact for homogeneous
 * deformations like the linear element; about one extra pass over the elements per step. */
typedef enum {
    PTT_TLED_LINEAR = 0, /* the standard linear tetrahedron (default) */
    PTT_TLED_ANP = 1     /* average nodal pressure tetrahedron */
} ptt_tled_element;

/* How mass scaling reaches target_dt. */
typedef enum {
    PTT_TLED_MASS_UNIFORM = 0,  /* one density factor for the whole mesh, set by its stiffest element */
    PTT_TLED_MASS_SELECTIVE = 1 /* each element only as much as it needs to be stable at target_dt, so
                                 * a few small elements do not make the whole mesh heavy */
} ptt_tled_mass_scaling;

/* What to compile. Start from pt_tled_default_def(); arrays are borrowed during compile only. */
typedef struct {
    pt_tled_material material;
    ptt_tled_element element;
    double damping;      /* alpha of the mass-proportional damping, 1/s */
    double safety;       /* stable substep = safety * dt_bound, in (0, 1] */
    double target_dt;    /* s; when above the stable substep, density is scaled to reach it (0: off) */
    ptt_tled_mass_scaling mass_scaling;
    double min_jacobian; /* an element whose volume ratio J falls to this counts as inverted: the
                          * explicit step still gives it a restoring force, the implicit solve
                          * refuses it */
    int parallel_min_elems; /* below this many elements the step runs on one thread (results are
                             * the same either way; only the start-up cost of a team differs) */
    const int *fixed;    /* nfixed node indices held at their reference position */
    int nfixed;
    const pt_surfmesh *fixed_surface; /* nodes within fixed_distance of it are held too (NULL: none) */
    double fixed_distance;           /* m */
    const pt_tled_dirichlet *dirichlet; /* prescribed displacements */
    int ndirichlet;
    const pt_tled_nodal_load *loads;
    int nloads;
    const pt_tled_surface_load *surface_loads;
    int nsurface_loads;
} pt_tled_def;

/* Thesis material (K = 1 MPa, G = 66 kPa, rho = 1000 kg/m^3), linear elements, no damping, safety 0.9,
 * no mass scaling, min_jacobian 0.01, parallel from 2048 elements, no boundary conditions. */
pt_tled_def pt_tled_default_def(void);

typedef struct {
    int nnode;
    int nelem;
    pt_tled_material material;
    ptt_tled_element element;
    double damping;      /* 1/s */
    double min_jacobian;
    int parallel_min_elems;
    double *x0;          /* nnode x 3, reference positions, m */
    int *elem;           /* 4 x nelem: corner a of element e is elem[a*nelem + e] */
    /* 3 x 3 x nelem: dh_a/dX_i of corners a = 0..2 at dhdx[(3a + i)*nelem + e]; corner 3's is
     * minus their sum, so it is not stored. 1/m. */
    double *dhdx;
    double *vol;         /* nelem, reference volumes, m^3 */
    double *nodal_vol;   /* nnode, reference volume of the quarter-elements around each node, m^3 */
    double *mass;        /* nnode, lumped masses rho V / 4 (times mass_scale), kg */
    double *inv_mass;    /* nnode, 1/kg */
    double wave_speed;   /* dilatational wave speed sqrt((K + 4G/3)/rho), m/s, unscaled */
    double min_altitude; /* smallest element altitude, m */
    double dt_critical;  /* min_altitude / wave_speed, s, unscaled (DESIGN.md 3's estimate) */
    /* 2 / (largest element frequency), s, unscaled: a guaranteed stability limit. For linear
     * tetrahedra with lumped masses it is about 0.7 dt_critical, and steps near dt_critical do
     * blow up without damping, so the substep derives from this one. */
    double dt_bound;
    double max_displacement; /* m: a node displaced farther than this (ten times the mesh's extent)
                              * is running away, and the advance is rolled back as for a non-finite
                              * value: an unstable explicit step grows through finite values first */
    double mass_scale;   /* scaled over physical mass, the whole mesh's, after reaching target_dt (1: none) */
    double dt_stable;    /* largest substep pt_tled_advance takes (safety * dt_bound, or target_dt when
                          * mass scaling reaches it), s */
    /* Nodal gather: the element slots of node n are slot[slot_ptr[n] .. slot_ptr[n+1]-1],
     * ascending; a slot is the offset 3 (a nelem + e) of its x force in pt_tled_scratch.fe. */
    int *slot_ptr;       /* nnode + 1 */
    int *slot;           /* 4 nelem */
    unsigned char *dmask; /* nnode, Dirichlet component mask (fixed nodes: 7) */
    double *dvalue;      /* nnode x 3, Dirichlet displacement at load_scale 1, m */
    double *load;        /* nnode x 3, external load at load_scale 1 (nodal + surface), N */
    int nconstrained;    /* nodes with a non-zero mask */
} pt_tled_model;

typedef struct {
    double *u;      /* nnode x 3, displacement at time, m */
    double *u_prev; /* nnode x 3, displacement at time - h, m */
    double *f_ext;  /* nnode x 3, forces the caller adds for the next advance (contact), N */
    double h;       /* substep of the last update, s (0 before the first) */
    double time;    /* s */
    double load_scale; /* multiplies the compiled loads and prescribed displacements (1) */
    long steps;     /* substeps taken */
    int warnings;   /* advances rolled back because a value blew up */
} pt_tled_state;

typedef struct {
    /* 4 x nelem x 3, element nodal forces: corner a of element e, component i at 3 (a nelem + e) + i
     * (a slot's three components share a cache line for the gather) */
    double *fe;
    double *p_node; /* nnode, nodal pressures of the average nodal pressure element, Pa */
    /* The last state known good, restored on rollback; NULL when the caller keeps its own copy
     * of the state (pt_step's backup) and restores it. */
    double *good_u, *good_u_prev; /* nnode x 3 */
    double good_h, good_time;
    long good_steps;
} pt_tled_scratch;

/* Validates the mesh (a degenerate or inverted element is named), the material and the
 * boundary conditions, and precomputes everything the step needs. */
int pt_tled_compile(const pt_tetmesh *mesh, const pt_tled_def *def, pt_tled_model *out,
                    char *err, size_t errsz);
void pt_tled_model_free(pt_tled_model *m);

/* At rest in the reference configuration (u = u_prev = 0). Prescribed displacements take effect
 * with the first advance or solve, so ramp load_scale when they are large. */
int pt_tled_state_init(const pt_tled_model *m, pt_tled_state *s);
void pt_tled_state_free(pt_tled_state *s);
int pt_tled_scratch_init(const pt_tled_model *m, pt_tled_scratch *w, const pt_tled_state *s);
void pt_tled_scratch_free(pt_tled_scratch *w);

/* Advances the state by dt (s) in ceil(dt / dt_stable) equal substeps, one OpenMP team for all
 * of them (a single thread below parallel_min_elems). An element may invert (J <= min_jacobian):
 * it gets a bounded force that pushes it back out (pt_tled_strain_energy continues through
 * J = 0). Returns 0, or 1 when a value became non-finite: then the state returns to the last
 * good one (the start of this advance, or of the previous one when the starting state itself is
 * bad) and warnings counts it; without a good copy (good_u NULL) the state is left part-way
 * through the advance, for the caller to restore. -1 for dt <= 0. No allocation, no I/O. */
int pt_tled_advance(const pt_tled_model *m, pt_tled_state *s, pt_tled_scratch *w, double dt);

/* Internal nodal forces f_int (nnode x 3, N) for displacements u (nnode x 3), using fe (12 nelem
 * doubles, laid out as pt_tled_scratch.fe) as work space (and f_int itself for the nodal
 * pressures of the average nodal pressure element). Returns the number of elements with
 * J <= min_jacobian (or non-finite). OpenMP over elements, fixed-order gather. */
int pt_tled_internal_forces(const pt_tled_model *m, const double *u, double *fe, double *f_int);

/* The largest natural frequency (rad/s) of the free nodes about displacements u: the square
 * root of the largest eigenvalue of M^-1 K(u), K the tangent of the internal forces, by `steps`
 * Lanczos steps on M^-1/2 K M^-1/2 from a fixed start, each product a forward difference of
 * pt_tled_internal_forces. The estimate approaches the eigenvalue from below; a stiffening mode
 * confined to a few stretched elements stands clear of the rest of the spectrum and is found in a
 * few steps. The same in any thread count (the vector sums are in a fixed order). fe: 12 nelem
 * doubles; work: 15 nnode doubles. Returns -1 when a force is not finite. No allocation. */
double pt_tled_max_frequency(const pt_tled_model *m, const double *u, double *fe, double *work, int steps);

/* Kinetic energy from the half-step velocity (u - u_prev)/h and strain energy at u, J (of the
 * model's element formulation; below J = 0.2 its J^-2/3 continues along its tangent line). */
void pt_tled_energy(const pt_tled_model *m, const pt_tled_state *s, double *kinetic, double *strain);
double pt_tled_strain_energy(const pt_tled_model *m, const double *u);

/* Neo-Hookean second Piola-Kirchhoff stress S (3x3 row-major, Pa) for deformation gradient
 * X (3x3 row-major) with J > 0.2, the formula the kernel uses there:
 * S = mu J^-2/3 (I - tr C/3 C^-1) + K J (J-1) C^-1. */
void pt_tled_pk2(const pt_tled_material *mat, const double X[9], double S[9]);

/* ---- implicit solver: Newton on the same internal forces, CHOLMOD for the tangent ---- */
typedef struct pt_implicit pt_implicit;

typedef struct {
    double tol;        /* residual norm relative to the load and internal force norms */
    int max_iter;      /* Newton iterations per increment */
    int max_increments; /* load increments (halved on failure) before giving up */
} pt_implicit_opts;

typedef struct {
    int iterations;  /* Newton iterations in total */
    int increments;  /* accepted load increments */
    double residual; /* final relative residual */
} pt_implicit_report;

pt_implicit_opts pt_implicit_default_opts(void); /* tol 1e-10, 30 iterations, 64 increments */

/* Sets up the sparsity pattern and the symbolic factorisation for model m (which must outlive it). */
pt_implicit *pt_implicit_create(const pt_tled_model *m, char *err, size_t errsz);
void pt_implicit_free(pt_implicit *im);

/* Static equilibrium under the loads, f_ext and prescribed displacements at s->load_scale,
 * starting from s->u; on success s->u holds it and the state is at rest (u_prev = u).
 * On failure the state is unchanged. */
int pt_implicit_static(const pt_tled_model *m, pt_implicit *im, pt_tled_state *s,
                       const pt_implicit_opts *opts, pt_implicit_report *rep, char *err, size_t errsz);

/* One implicit dynamic step of size h (s): M (u1 - 2u + u_prev)/h^2 + alpha M (u1 - u)/h
 * + F(u1) = R, unconditionally stable; the state advances as after pt_tled_advance. */
int pt_implicit_step(const pt_tled_model *m, pt_implicit *im, pt_tled_state *s, double h,
                     const pt_implicit_opts *opts, pt_implicit_report *rep, char *err, size_t errsz);

/* Element tangent stiffness (12 x 12, row-major, dof 3a + i) at displacements u; the
 * derivative of the linear element's nodal forces (whatever the model's formulation: the average
 * nodal pressure element couples the elements around each node, and the implicit solver
 * assembles that part itself). Returns 0, or -1 when the element is inverted. */
int pt_tled_element_tangent(const pt_tled_model *m, int e, const double *u, double K[144]);

#endif
