/* The bushing element (thesis 3.2.4.1): translational springs with a rest length and
 * rotational springs for flexion, extension, lateral bending and axial rotation, each with its
 * own stiffness, dead zone, range limit and damping. Angles come from the swing-twist
 * decomposition of the child anchor's rotation relative to the parent anchor (twist about the
 * neck axis y; swing about x (bend) and z (lateral) in the twisted frame), so no axis is lost
 * at 90 degrees. */
#ifndef PARTUS_BUSHING_H
#define PARTUS_BUSHING_H

#include "rigid_system.h"

/* Torque of one rotational spring at angle th (rad) for stiffness k (N m/rad), dead zone,
 * range limit (0 = none), limit factor and stop stiffness; *tangent gets d|torque|/d|th|. */
double bushing_axis_torque(double th, double k, double dead, double max, double factor,
                           double k_stop, double *tangent);

/* Adds bushing b's forces and their linearisation to the system and records its angles,
 * torques, force and stretch in the data. */
void bushing_apply(rigid_system *s, int b);

/* Relative rotation of bushing b's child anchor in its parent anchor frame, as the angles
 * [bend (+ flexion), twist, lateral] in rad. */
void bushing_angles(const pt_model *m, const pt_data *d, int b, double out[3]);

#endif
