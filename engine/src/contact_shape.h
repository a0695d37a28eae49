/* Convex collision shapes in their body frame, their support mappings (for libccd) and their
 * bounding boxes at a pose. */
#ifndef PARTUS_CONTACT_SHAPE_H
#define PARTUS_CONTACT_SHAPE_H

#include <ccd/ccd.h>

#include "partus/math.h"

typedef enum {
    PTT_CONVEX_SPHERE = 0,    /* size[0] radius */
    PTT_CONVEX_CAPSULE,       /* size[0] radius, size[1] half-length of the segment along body y */
    PTT_CONVEX_ELLIPSOID,     /* size[0..2] semi-axes along body x, y, z */
    PTT_CONVEX_BOX,           /* size[0..2] half-extents along body x, y, z */
    PTT_CONVEX_HULL,          /* convex hull of npoint points (body frame) */
    PTT_CONVEX_CYLINDER,      /* size[0] radius, size[1] half-length along body y */
} ptt_convex;

typedef struct pt_convex {
    ptt_convex type;
    double size[3];      /* m, meaning by type */
    int npoint;          /* hull only */
    const double *point; /* npoint x 3, m, body frame; hull only; owned by the caller */
} pt_convex;

/* A shape placed in some frame: position and orientation of its body frame there, grown by a
 * margin (m, >= 0) in every direction (the shape's Minkowski sum with a ball). */
typedef struct {
    const pt_convex *shape;
    pt_vec3 pos;
    pt_quat quat;
    double margin;
} pt_convex_pose;

/* The convex shape of a body's primitive (enum ptt_shape of partus/model.h); -1 for none. */
int ptu_convex_from_shape(int shape, const double *size, pt_convex *out);

/* Checks sizes and points; returns 0 or -1 with a message naming the bad field. */
int ptu_convex_check(const pt_convex *s, char *err, size_t errsz);

/* Farthest point of the shape along direction d (body frame, need not be unit). */
pt_vec3 ptu_convex_support_local(const pt_convex *s, pt_vec3 d);
/* The same for a placed shape (margin included), in the frame it is placed in. */
pt_vec3 ptu_convex_support(const pt_convex_pose *c, pt_vec3 d);
/* Bounding box of a placed shape, margin included. */
void ptu_convex_aabb(const pt_convex_pose *c, double lo[3], double hi[3]);
/* A length that sets the scale of contact clustering: the smallest half-size of the shape (m). */
double ptu_convex_min_radius(const pt_convex *s);
/* 1 when the shape (no margin) certainly does not touch triangle abc (placed frame): exact for
 * spheres and ellipsoids (an affine map makes them the unit ball and keeps the triangle a
 * triangle), the bounding sphere for the rest. */
int ptu_convex_misses_triangle(const pt_convex_pose *c, pt_vec3 a, pt_vec3 b, pt_vec3 cc);
/* 1 when point p (placed frame) lies inside the shape (no margin); exact for every shape but
 * the hull, for which it answers 1 inside its bounding sphere. */
int ptu_convex_may_contain(const pt_convex_pose *c, pt_vec3 p);
/* The same for point l in the shape's body frame. */
int ptu_convex_may_contain_local(const pt_convex *s, pt_vec3 l);
/* Depth of point p (placed frame) inside the shape and the unit outward normal at its closest
 * surface point: 1 inside, 0 outside, -1 where there is no closed form (a hull, or a margin);
 * contact_shape_depth.c. */
int ptu_convex_depth(const pt_convex_pose *c, pt_vec3 p, pt_vec3 *n, double *depth);
/* Radius of a sphere about the body origin that holds the shape (m). */
double ptu_convex_bound_radius(const pt_convex *s);
/* Shapes that rest on several points at once: a box or hull on its corners, a capsule on its two
 * end spheres, a cylinder on points of its rims. ncorner is 8 for a box, npoint for a hull, 2 for
 * a capsule, 16 for a cylinder, else 0; corner i is in the body frame; corner_radius is the
 * radius around each corner (the capsule's, else 0). */
int ptu_convex_ncorner(const pt_convex *s);
pt_vec3 ptu_convex_corner(const pt_convex *s, int i);
double ptu_convex_corner_radius(const pt_convex *s);

/* libccd callbacks: obj is a const pt_convex_pose *. */
void ptu_convex_ccd_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out);
void ptu_convex_ccd_center(const void *obj, ccd_vec3_t *out);

#endif
