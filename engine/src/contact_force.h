/* Contact response: a penalty spring and damper along the normal and a stick spring with Coulomb
 * limit in the tangent plane, per manifold point; equal and opposite wrenches on the two bodies. */
#ifndef PARTUS_CONTACT_FORCE_H
#define PARTUS_CONTACT_FORCE_H

#include "contact_manifold.h"

typedef struct {
    double stiffness;         /* N/m, normal spring per point */
    double damping;           /* N s/m, normal damper per point (the force never pulls) */
    double friction;          /* Coulomb coefficient, dimensionless */
    double tangent_stiffness; /* N/m, stick spring per point */
    double tangent_damping;   /* N s/m, stick damper per point */
} pt_contact_params;

/* Motion of a body at the start of the step (world frame). */
typedef struct {
    pt_vec3 pos;    /* origin of the body frame (the point torques are about), m */
    pt_vec3 vel;    /* of that point, m/s */
    pt_vec3 angvel; /* rad/s */
} pt_contact_body;

typedef struct {
    pt_vec3 force;  /* N */
    pt_vec3 torque; /* N m, about the body's pos */
} pt_wrench;

/* Stiffness and damping of one point for an implicit step to take along the normal and in the
 * tangent plane: zero where the point exerts nothing, tangential only while it sticks. */
typedef struct {
    double kn, cn, kt, ct; /* N/m, N s/m, N/m, N s/m */
} pt_contact_gain;

/* Defaults for a body of mass `mass` (kg) resting on `npoint` points under gravity g (m/s^2)
 * with static penetration `depth` (m): k = m g / (npoint depth), critical damping of that
 * spring, tangential spring equal to k. */
pt_contact_params ptu_contact_params_default(double mass, double g, double depth, int npoint, double friction);

/* Checks every field is finite and non-negative (friction < 10); -1 and a message otherwise. */
int ptu_contact_params_check(const pt_contact_params *p, char *err, size_t errsz);

/* Forces of manifold mf over a step dt (s). Advances each point's stick spring, adds the wrench on
 * body a into *on_a and its reaction into *on_b, writes the force on a at each point into
 * point_force and the point's gains into gain (mf->n entries each; either may be NULL).
 * A speculative point (depth <= 0) that the approach speed closes within dt gets the pull
 * k depth with gain kn = k, so that an implicit step applies k times its depth at the end of
 * the step; it reports no force. Other speculative points do nothing. */
void ptu_contact_forces(const pt_contact_params *p, pt_manifold *mf, double dt, const pt_contact_body *a,
                        const pt_contact_body *b, pt_wrench *on_a, pt_wrench *on_b, pt_vec3 *point_force,
                        pt_contact_gain *gain);

#endif
