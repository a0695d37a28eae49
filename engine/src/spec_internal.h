/* The parsed, validated scenario (the definition of pt_spec). Values are SI. */
#ifndef PARTUS_SPEC_INTERNAL_H
#define PARTUS_SPEC_INTERNAL_H

#include "partus/model.h"
#include "spec_read.h"
#include "labour_fields.h"
#include "contact_spec.h"
#include "spec_tissue.h"

#define PT_SPEC_MAX_BODY 16
#define PT_SPEC_MAX_LOAD 32
#define PT_SPEC_MAX_BUSHING 8
#define PT_SPEC_MAX_TISSUE 8

typedef struct {
    char name[PT_NAME_LEN];
    double mass;
    double inertia[3];      /* principal moments, kg m^2; computed from the shape when absent */
    int inertia_given;
    double lin_damp, rot_damp;
    double pos[3];          /* body frame origin, m */
    double quat[4];
    double com[3];          /* centre of mass in the body frame */
    double vel[3], angvel[3];
    int fixed;
    int shape;
    double size[3];
    double shape_quat[4];   /* the shape's axes in the body frame */
} spec_body;

typedef struct {
    int model;              /* enum ptt_neck */
    char preset[64];
    char parent[PT_NAME_LEN], child[PT_NAME_LEN];
    double parent_anchor[3];/* neck base in the trunk frame, m */
    double child_anchor[3]; /* neck top (foramen magnum) in the head frame, m */
    double length;          /* m */
    int distance;           /* translation as one distance spring (NM01/NM02) */
    double p[PT_BUSHING_NPARAM];       /* SI; NM04: the upper bushing */
    double p_lower[PT_BUSHING_NPARAM]; /* NM04: the lower bushing */
    double middle_mass, middle_radius;
} spec_neck;

typedef struct {
    char name[PT_NAME_LEN], parent[PT_NAME_LEN], child[PT_NAME_LEN];
    double parent_anchor[3], child_anchor[3]; /* in each body's frame, m */
    double length;          /* rest length along the parent anchor's y, m */
    int distance;           /* translation as one distance spring */
    int release_event;      /* enum ptt_event after which the bushing lets go, -1 = never */
    double p[PT_BUSHING_NPARAM];
} spec_bushing;

typedef struct {
    char body[PT_NAME_LEN];
    int frame_neck;         /* 1: axes of the neck's trunk anchor, 0: world */
    double force[3], torque[3];
    double start, end;
} spec_load;

typedef struct {
    char head[PT_NAME_LEN], trunk[PT_NAME_LEN];
    int position;           /* enum ptt_fetal_position, -1 = bodies as written */
    double head_position[3];/* where the head frame origin goes with a fetal position, m */
    double tilt;            /* rad, anterior pelvis tilt */
    double spines_y, outlet_y;
    double axis[3];         /* unit push direction before tilt */
    double point[3];        /* on the trunk, trunk frame */
    double p[PT_LABOUR_NPARAM];
} spec_labour;

struct pt_spec {
    char name[64];
    double dt, duration;
    double gravity[3];
    int nbody;
    spec_body body[PT_SPEC_MAX_BODY];
    int has_neck;
    spec_neck neck;
    int nload;
    spec_load load[PT_SPEC_MAX_LOAD];
    int nbushing;           /* the "bushings" section (sacrum, coccyx, trunk upright spring) */
    spec_bushing bushing[PT_SPEC_MAX_BUSHING];
    int has_labour;
    spec_labour labour;
    spec_contact contact;   /* contact.enabled = 0 when the scenario has no contact section */
    int ntissue;            /* the "tissues" section */
    spec_tissue tissue[PT_SPEC_MAX_TISSUE];
    char data_dir[512];
};

/* Reads the "labour" section into spec->labour (bodies must be read already). */
void spec_read_labour(json_t *labour, pt_spec *spec, spec_errors *e);

/* Bodies of the spec as the model starts them: a labour section's fetal position and pelvis
 * tilt applied to the head and trunk. */
void spec_place_fetus(const pt_spec *spec, spec_body *out);

/* Reads the "bushings" section (bodies must be read already). */
void spec_read_bushings(json_t *list, pt_spec *spec, spec_errors *e);

/* Bushing fields present in o overwrite p[] (SI); defaults for a fresh block. */
void spec_read_bushing_fields(json_t *o, const char *path, double *p, spec_errors *e);
void spec_bushing_defaults(double *p);

/* Reads the "neck" section (with its preset) into spec->neck. */
void spec_read_neck(json_t *neck, const char *data_dir, pt_spec *spec, spec_errors *e);

#endif
