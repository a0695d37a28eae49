/* The scenario's "contact" section, as parsed and validated (SI values). */
#ifndef PARTUS_CONTACT_SPEC_H
#define PARTUS_CONTACT_SPEC_H

#include "partus/anatomy.h"
#include "partus/model.h"
#include "partus/spec.h"
#include "spec_read.h"

#define PT_CONTACT_MAX_MESH 8
#define PT_CONTACT_MAX_BODY 16
#define PT_CONTACT_PATH_LEN 512

enum { PT_CMESH_OBJ = 0, PT_CMESH_FUNNEL, PT_CMESH_GRID, PT_CMESH_PELVIS };

/* The pelvis mesh's bone: a ptt_pelvis_bone, or all four as one mesh. */
#define PT_CMESH_ALL_BONES PTT_PELVIS_NBONE

typedef struct {
    char body[PT_NAME_LEN];        /* the body that carries the mesh */
    int kind;                      /* PT_CMESH_* */
    char path[PT_CONTACT_PATH_LEN]; /* OBJ file, resolved */
    double scale[3];               /* applied to the mesh's coordinates first */
    double pos[3], quat[4];        /* mesh frame in the body frame */
    double funnel[4];              /* top radius, bottom radius, height, wall (m) */
    int funnel_n[2];               /* segments, rings */
    double grid[2];                /* size x, z (m) */
    int grid_n[2];                 /* cells x, z */
    int pelvis_source;             /* a ptt_pelvis_type or ANAT_SOURCE_VHF */
    int pelvis_bone;               /* a ptt_pelvis_bone or PT_CMESH_ALL_BONES */
    int pelvis_decimated;          /* the VHF's 12k-triangle parts */
} spec_contact_mesh;

typedef struct {
    int enabled;
    double stiffness, damping, friction, tangent_stiffness, tangent_damping; /* N/m, N s/m, -, N/m, N s/m */
    int nmesh;
    spec_contact_mesh mesh[PT_CONTACT_MAX_MESH];
    int nbody;                     /* 0: every body with a shape and no mesh collides */
    char body[PT_CONTACT_MAX_BODY][PT_NAME_LEN];
} spec_contact;

/* Reads the section into *c. Relative OBJ paths resolve against PARTUS_ANATOMY_DIR when set,
 * else against data_dir; a missing file is an error naming the JSON path. Body names are
 * checked against the scenario later, by spec_check_contact_bodies. */
void spec_read_contact(json_t *o, const char *data_dir, spec_contact *c, spec_errors *e);

/* Reports contact bodies and mesh bodies that name no body of scenario s (call after the
 * bodies are read). */
void spec_check_contact_bodies(const pt_spec *s, spec_errors *e);

#endif
