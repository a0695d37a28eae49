/* pt_model: everything about a scene that does not change while it runs. Built by pt_compile
 * from a validated spec; read-only afterwards (pt_step takes it const). Arrays are flat, with
 * their shape in the comment; units are SI and frames are those of DESIGN.md (pelvis frame for
 * world quantities). */
#ifndef PARTUS_MODEL_H
#define PARTUS_MODEL_H

#include <stddef.h>
#include "partus/math.h"
#include "partus/spec.h"

#define PT_NAME_LEN 32

enum ptt_shape {            /* visual and collision primitive of a body */
    PT_SHAPE_NONE = 0,
    PT_SHAPE_SPHERE,        /* size[0] = radius */
    PT_SHAPE_ELLIPSOID,     /* size = semi-axes x, y, z */
    PT_SHAPE_BOX,           /* size = half-extents x, y, z */
    PT_SHAPE_CAPSULE,       /* size[0] = radius, size[1] = half-length along y */
    PT_SHAPE_CYLINDER,      /* size[0] = radius, size[1] = half-length along y */
};

enum ptt_neck {             /* fetal neck models of the thesis (3.3) */
    PT_NECK_NONE = 0,
    PT_NECK_NM01,           /* compression/tension + torsion with an active angle */
    PT_NECK_NM02,           /* NM01 + flexion/extension bending */
    PT_NECK_NM03,           /* one-pivot 6-DOF bushing */
    PT_NECK_NM04,           /* two pivots with a middle body */
};

enum ptt_axis {             /* rotational axes of a bushing, in its anchor frame */
    PT_AX_BEND = 0,         /* about x: + flexion, - extension */
    PT_AX_TWIST = 1,        /* about y, the neck axis: axial rotation */
    PT_AX_LATERAL = 2,      /* about z: lateral bending */
};

/* Parameters of one bushing element; also the layout of its runtime parameters in
 * pt_data.param (PT_BUSHING_NPARAM doubles per bushing, in this order). */
enum ptt_bushing_param {
    PT_BP_K_COMPRESSION,    /* N/m, axial spring when shorter than rest */
    PT_BP_K_TENSION,        /* N/m, axial spring when longer than rest */
    PT_BP_K_SHEAR,          /* N/m, transverse springs */
    PT_BP_C_LINEAR,         /* N s/m */
    PT_BP_K_FLEXION,        /* N m/rad */
    PT_BP_K_EXTENSION,
    PT_BP_K_LATERAL,
    PT_BP_K_AXIAL,
    PT_BP_DEAD_FLEXION,     /* rad: the spring is inactive below this angle */
    PT_BP_DEAD_EXTENSION,
    PT_BP_DEAD_LATERAL,
    PT_BP_DEAD_AXIAL,
    PT_BP_MAX_FLEXION,      /* rad: beyond this the stiffness is multiplied by LIMIT_FACTOR; 0 = no limit */
    PT_BP_MAX_EXTENSION,
    PT_BP_MAX_LATERAL,
    PT_BP_MAX_AXIAL,
    PT_BP_C_FLEXION,        /* N m s/rad */
    PT_BP_C_EXTENSION,
    PT_BP_C_LATERAL,
    PT_BP_C_AXIAL,
    PT_BP_LIMIT_FACTOR,     /* dimensionless, the thesis uses 1000 */
    PT_BP_K_STOP,           /* N m/rad, base of the hard stop for an axis with no stiffness */
    PT_BUSHING_NPARAM
};

/* A load written in the scenario: constant force and torque on a body during [start, end). */
typedef struct {
    int body;
    int frame_bushing;      /* -1: world axes; else axes of this bushing's parent anchor */
    double force[3];        /* N */
    double torque[3];       /* N m */
    double start, end;      /* s */
} pt_load;

typedef struct pt_param_info pt_param_info;

typedef struct pt_model {
    char name[64];
    double dt;              /* s, time step */
    double gravity[3];      /* m/s^2, zero when gravity is off */

    int nbody;
    char (*body_name)[PT_NAME_LEN];
    double *body_mass;      /* nbody, kg */
    double *body_inertia;   /* nbody x 3, principal moments about the body frame axes, kg m^2 */
    double *body_lin_damp;  /* nbody, N s/m, on the velocity of the centre of mass */
    double *body_rot_damp;  /* nbody, N m s/rad */
    int *body_fixed;        /* nbody, 1 = held in place */
    double *body_com;       /* nbody x 3, centre of mass in the body frame, m */
    double *body_pos0;      /* nbody x 3, initial position of the centre of mass, m */
    double *body_quat0;     /* nbody x 4, initial orientation */
    double *body_vel0;      /* nbody x 3, initial velocity of the centre of mass, m/s */
    double *body_angvel0;   /* nbody x 3, initial angular velocity, rad/s, world frame */
    int *body_shape;        /* nbody, enum ptt_shape */
    double *body_size;      /* nbody x 3, m, see enum ptt_shape */
    double *body_shape_quat;/* nbody x 4, the shape's axes in the body frame (x, y, z, w) */
    int nfree;              /* bodies that move */
    int *body_free_index;   /* nbody, index among moving bodies or -1 */

    int nbushing;
    char (*bushing_name)[PT_NAME_LEN];
    int *bushing_parent;    /* nbushing, body index */
    int *bushing_child;     /* nbushing */
    double *bushing_parent_pos;  /* nbushing x 3, anchor in the parent body frame, m */
    double *bushing_parent_quat; /* nbushing x 4 */
    double *bushing_child_pos;   /* nbushing x 3, anchor in the child body frame, m */
    double *bushing_child_quat;  /* nbushing x 4 */
    double *bushing_rest_length; /* nbushing, m, child anchor along the parent anchor's +y */
    int *bushing_release;   /* nbushing, enum ptt_event after which it exerts nothing, -1 = never */
    int *bushing_distance;  /* nbushing, 1 = translation is one spring on the anchor distance
                               (NM01, NM02), 0 = three springs on the anchor offset (bushing) */

    int neck_model;         /* enum ptt_neck */
    int neck_bushing;       /* the bushing nearest the head (NM04: upper), or -1 */
    int neck_bushing_lower; /* NM04 only: the lower bushing, else -1 */

    int nload;
    pt_load *load;          /* nload */

    /* labour scene: has_labour = 0 and bodies -1 when the scenario has no labour section */
    int has_labour;
    int head_body, trunk_body;
    double spines_y;        /* m, pelvis frame y of the interspinous plane */
    double outlet_y;        /* m, y of the outlet plane */
    double expulsion_axis[3];  /* unit, pelvis frame: the push along the birth canal */
    double expulsion_point[3]; /* where it acts on the trunk, from its centre of mass, trunk frame */
    int fetal_position;     /* enum ptt_fetal_position */
    int labour_param_adr;   /* first of PT_LABOUR_NPARAM slots in param */

    int nparam;             /* runtime parameters (descriptors) */
    pt_param_info *param_info; /* nparam */
    int nslot;              /* SI values behind them: pt_data.param[nslot] */
    double *param_default;  /* nslot */
    int *bushing_param_adr; /* nbushing, first index of the bushing's block in param */
    int *body_param_adr;    /* nbody, first of the body's two damping parameters in param */

    struct pt_contact_model *contact; /* collision meshes and body pairs (engine/src/contact_model.h),
                               NULL when the scenario has no contact section */
    struct pt_tissue_model *tissues; /* soft tissues (engine/src/tissue_model.h), NULL when none */

    const char *credit;     /* the attribution the scene's anatomy asks for (PT_VHF_CREDIT when it
                               uses the Visible Human Female pelvis), or NULL */

    size_t arena_size;      /* bytes of scratch that pt_step may use */
    unsigned long long layout_hash; /* identifies the state layout for snapshots */
} pt_model;

/* Compiles a validated spec into a model. NULL on error (message in err). */
pt_model *pt_compile(const pt_spec *spec, char *err, size_t errsz);

void pt_model_free(pt_model *m);

/* Index of the body with this name, or -1. */
int pt_body_index(const pt_model *m, const char *name);

#endif
