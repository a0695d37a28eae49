/* Soft tissue against a rigid body, by projection (thesis 4.5; Lapeer et al.'s TLED with a
 * projection-based contact): tissue nodes that end a step inside the body are moved back onto
 * its surface, with Coulomb friction at the position level, and the force that correction
 * implies on each node (m dx / dt^2) is returned to the body as a reaction. Works for convex
 * shapes (libccd MPR from the body's centre) and for closed triangle meshes such as the fetal
 * head's own (closest point on the mesh, inside by the angle-weighted pseudonormal). */
#ifndef PARTUS_CONTACT_TISSUE_H
#define PARTUS_CONTACT_TISSUE_H

#include "contact_force.h"
#include "trimesh_sdf.h"

typedef struct {
    double friction; /* Coulomb coefficient between tissue and body, dimensionless */
} pt_tissue_contact_params;

/* The body as tissue sees it: a convex shape, or (convex NULL) a closed mesh with its tree and
 * optionally its distance field (which lets nodes clear of the surface skip the closest-point
 * search), placed by the pose of its frame; motion gives the surface velocity and the point
 * torques are about. */
typedef struct {
    const pt_convex *convex;
    const pt_trimesh *mesh;
    const pt_bvh *bvh;
    const pt_sdf *sdf;
    pt_vec3 pos;
    pt_quat quat;
    pt_contact_body motion;
} pt_tissue_body;

/* Projects the nodes of x (nnode x 3, world, m; updated in place) that lie inside body b onto its
 * surface. x_prev (nnode x 3) holds the positions one step earlier, for friction: a node's
 * tangential slip over the body's surface during the step is removed while it is within
 * friction x the normal correction (stick), else cut by that much (slip). mass: nodal masses
 * (kg); fixed: optional flags of prescribed nodes, left alone; dt in s. Adds the tissue's force
 * on the body (the reaction to the corrections) into *on_body and returns the number of nodes
 * projected. Allocates nothing. */
int ptu_tissue_project(const pt_tissue_contact_params *p, const pt_tissue_body *b, int nnode, double *x,
                       const double *x_prev, const double *mass, const unsigned char *fixed, double dt,
                       pt_wrench *on_body);

/* A tissue's nodes for ptu_tissue_project_nodes: world positions x0 + u, with u updated in place. */
typedef struct {
    int nnode;
    const double *x0;            /* nnode x 3 reference positions (m), or NULL: u holds the positions */
    double *u;                   /* nnode x 3 displacements from x0 (m) */
    const double *u_prev;        /* u one step earlier, for friction */
    const double *mass;          /* nnode nodal masses, kg */
    const unsigned char *fixed;  /* nnode flags of prescribed nodes, left alone; or NULL */
} pt_tissue_nodes;

/* Work space of ptu_tissue_project_nodes, the caller's, nnode entries each. */
typedef struct {
    unsigned char *projected; /* whether the node was inside the body and moved */
    pt_wrench *reaction;      /* the node's push on the body, torque about motion.pos; set where projected */
} pt_tissue_project_work;

/* Below this many nodes a projection stays on the calling thread: starting the thread team would
 * cost about what the second thread saves. */
#define PT_TISSUE_PROJECT_PARALLEL_MIN_NODES 2048

/* ptu_tissue_project on a tissue's displacements, which saves the caller a copy of every node's
 * position, with the nodes shared among the OpenMP threads from
 * PT_TISSUE_PROJECT_PARALLEL_MIN_NODES nodes up. Flags the nodes it moved in work->projected.
 * The reactions are summed in node order afterwards, so the displacements, *on_body and the count
 * are the same, bit for bit, for any number of threads; with x0 NULL they are ptu_tissue_project's.
 * Allocates nothing. */
int ptu_tissue_project_nodes(const pt_tissue_contact_params *p, const pt_tissue_body *b, const pt_tissue_nodes *t,
                             double dt, const pt_tissue_project_work *work, pt_wrench *on_body);

#endif
