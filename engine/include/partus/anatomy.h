/* Anatomy: the parametric fetal head and trunk, and the maternal bony pelvis (procedural from
 * pelvimetry, or the Visible Human Female pelvis read from an anatomy directory), all as closed,
 * outward-oriented triangle meshes with their landmarks. Everything is in metres and radians.
 * Head frame: origin at the foramen magnum, +y towards the vertex, +z towards the face, +x fetal
 * left. Trunk frame: origin at the base of the neck, +y cranial, +z anterior, +x fetal left.
 * Pelvis frame: origin at the centre of the inlet, +y along the inlet axis (cranial), +z anterior
 * in the inlet plane, +x maternal left. Building a mesh allocates; nothing here runs in a step. */
#ifndef PARTUS_ANATOMY_H
#define PARTUS_ANATOMY_H

#include <stddef.h>

#include "partus/math.h"

typedef struct pt_trimesh pt_trimesh;

/* ---- fetal head ---- */

/* The four classic diameters, each measured as a chord through the centre of the cranium in a
 * fixed direction of the head frame (the diameters' directions below), and the mass. */
typedef struct pt_head_params {
    double bpd_m;            /* biparietal: along x */
    double of_m;             /* occipito-frontal: along z */
    double sob_m;            /* sub-occipito-bregmatic: PT_HEAD_SOB_ELEV_DEG above +z (towards the bregma) */
    double mv_m;             /* mento-vertical: PT_HEAD_MV_ELEV_DEG above +z (chin to vertex) */
    double mass_kg;
    double fm_posterior_m;   /* foramen magnum behind the centre of the cranium, along -z */
    int nseg, nring;         /* tessellation of the surface (segments around, rings pole to pole) */
} pt_head_params;

/* Directions of the SOB and MV chords, degrees from +z towards +y in the sagittal (y-z) plane. */
#define PT_HEAD_SOB_ELEV_DEG 35.0
#define PT_HEAD_MV_ELEV_DEG 120.0

typedef struct pt_head_info {
    pt_vec3 centre;         /* centre of the cranium, which is also the centre of mass */
    pt_vec3 foramen_magnum; /* the origin: (0, 0, 0) */
    pt_vec3 vertex;         /* highest point (+y) */
    pt_vec3 occiput;        /* back of the head on the OF chord (-z) */
    pt_vec3 face;           /* front of the head on the OF chord (+z, the glabella) */
    pt_vec3 bregma, suboccipital, chin, vertex_mv; /* ends of the SOB and MV chords */
    double mass_kg;
    double inertia[9];      /* kg m^2 about the centre, head frame, row-major */
    double volume_m3;
} pt_head_info;

/* Term neonate: BPD 9.4 cm (Ismail et al. 2018 via the thesis, 4.7.3), OF 11.5 cm, SOB 9.5 cm,
 * MV 13.5 cm, mass 1.5 kg (thesis Table 4.5), foramen magnum 1.5 cm behind the centre. */
void pt_head_params_default(pt_head_params *p);

/* Reads preset name of the head section of a file like assets/anatomy/fetus-presets.json (the
 * fields it lists override the defaults). Returns 0, or PT_ENOENT / PT_EINVAL with a message. */
int pt_head_params_load(const char *path, const char *name, pt_head_params *p, char *err, size_t errsz);

/* Builds the convex head surface (a solid ellipsoid whose chords are the four diameters) and its
 * landmarks. Returns 0, or a negative PT_E code with a message in err (out of range, or diameters
 * that no ellipsoid has); mesh and info are then untouched. */
int pt_anatomy_head(const pt_head_params *p, pt_trimesh *mesh, pt_head_info *info, char *err, size_t errsz);

/* The same head as a placed primitive, for contact: semi-axes along its principal axes (BPD,
 * then the shortest and longest sagittal ones), the rotation (x, y, z, w) from that principal
 * frame to the head frame (a turn about x), and the centre of the cranium relative to the foramen
 * magnum (head frame). Errors as pt_anatomy_head. */
int pt_head_ellipsoid(const pt_head_params *p, double semi[3], double quat[4], double centre[3], char *err,
                      size_t errsz);

/* ---- fetal trunk ---- */

enum ptt_trunk_variant { PTT_TRUNK_WHOLE = 0, PTT_TRUNK_HALF = 1 };

typedef struct pt_trunk_params {
    double bisacromial_m;  /* shoulder width, along x */
    double chest_depth_m;  /* antero-posterior depth at the shoulders, along z */
    double length_m;       /* whole trunk, base of the neck to the buttocks */
    double shoulder_drop_m;/* shoulders below the base of the neck */
    double mass_kg;
    int variant;           /* PTT_TRUNK_WHOLE, or PTT_TRUNK_HALF: cut flat at half the length (thesis 4.3.4) */
    int nseg, nring;
} pt_trunk_params;

typedef struct pt_trunk_info {
    pt_vec3 neck_base;      /* the origin, where the neck attaches */
    pt_vec3 shoulder_l, shoulder_r; /* acromia: ends of the bisacromial diameter */
    pt_vec3 centre_of_mass;
    double mass_kg;
    double inertia[9];      /* kg m^2 about the centre of mass, trunk frame */
    double volume_m3;
    double length_m;        /* of the mesh along y */
} pt_trunk_info;

/* Term neonate: bisacromial 12.4 cm (term mean, Verspyck et al. 1999: 12.06-12.76 cm), chest depth
 * 9.5 cm, length 22 cm, shoulders 3 cm below the neck, mass 2.5 kg (thesis Table 4.5), whole. */
void pt_trunk_params_default(pt_trunk_params *p);

/* As pt_head_params_load, for the trunk section. */
int pt_trunk_params_load(const char *path, const char *name, pt_trunk_params *p, char *err, size_t errsz);

/* Builds the convex trunk surface and its landmarks; errors as pt_anatomy_head. */
int pt_anatomy_trunk(const pt_trunk_params *p, pt_trimesh *mesh, pt_trunk_info *info, char *err, size_t errsz);

/* ---- maternal pelvis ---- */

/* Pelvimetry: what the procedural pelvis is built from and what pt_anatomy_pelvimetry measures. */
typedef struct pt_pelvimetry {
    double conjugate_m;         /* inlet AP: obstetric conjugate, promontory to the nearest point of the symphysis */
    double inlet_transverse_m;  /* between the linea terminalis, on the line PT_INLET_TRANSVERSE_* below */
    double interspinous_m;      /* between the ischial spines */
    double intertuberous_m;     /* between the inner borders of the ischial tuberosities */
    double outlet_ap_m;         /* lower border of the symphysis to the tip of the coccyx */
    double sacral_depth_m;      /* sacral curvature: deepest point of the anterior sacral hollow
                                   behind the promontory-sacrococcygeal chord */
    double subpubic_angle_rad;  /* at the lower border of the symphysis, between the tuberosities */
} pt_pelvimetry;

/* The inlet transverse diameter is measured along x on the line that crosses the true conjugate
 * at this fraction of it from the promontory, this far below the inlet plane (as the Visible
 * Human Female pelvimetry file defines it). */
#define PT_INLET_TRANSVERSE_FRACTION 0.35
#define PT_INLET_TRANSVERSE_BELOW_M 0.03

enum ptt_pelvis_bone { PTT_HIP_LEFT = 0, PTT_HIP_RIGHT, PTT_SACRUM, PTT_COCCYX, PTT_PELVIS_NBONE };

typedef struct pt_pelvis_landmarks {
    pt_vec3 promontory, symph_top, symph_bottom, symph_obstetric;
    pt_vec3 inlet_transverse_l, inlet_transverse_r;
    pt_vec3 spine_l, spine_r, tuber_l, tuber_r;
    pt_vec3 coccyx_tip, sacrococcygeal;
} pt_pelvis_landmarks;

/* A hinge: origin on the joint, x_axis the flexion axis, both in the pelvis frame. */
typedef struct pt_joint_frame {
    pt_vec3 origin;
    pt_vec3 x_axis;
    pt_quat orientation;    /* rotates the joint frame (x_axis, y up the distal bone) into the pelvis frame */
} pt_joint_frame;

/* Measures beyond the seven pelvimetry inputs, for comparison with published pelvimetry. */
typedef struct pt_pelvimetry_extra {
    double true_conjugate_m;       /* promontory to the top of the symphysis */
    double diagonal_conjugate_m;   /* promontory to the lower border of the symphysis */
    double outlet_ap_sacrococcygeal_m;
    double bi_iliac_m;             /* widest outer breadth of the hip bones */
    double inlet_angle_rad;        /* inlet plane to the source frame's horizontal (x-z) plane */
} pt_pelvimetry_extra;

typedef struct pt_pelvis {
    pt_trimesh *bone[PTT_PELVIS_NBONE]; /* owned; pelvis frame */
    pt_pelvis_landmarks lm;             /* pelvis frame */
    pt_joint_frame sacroiliac;          /* transverse axis through both sacroiliac joints */
    pt_joint_frame sacrococcygeal;
    pt_pelvimetry measured;             /* pt_anatomy_pelvimetry of the meshes */
    pt_pelvimetry_extra extra;
    double to_pelvis[12];               /* source frame -> pelvis frame: row-major 3x3 rotation, then translation */
} pt_pelvis;

/* Caldwell-Moloy types; the numbers and their sources are in assets/anatomy/pelvimetry-presets.json. */
enum ptt_pelvis_type { PTT_GYNECOID = 0, PTT_ANDROID, PTT_ANTHROPOID, PTT_PLATYPELLOID, PTT_PELVIS_NTYPE };

/* Fills *p with the embedded preset of a type; returns 0 or PT_EINVAL for an unknown type. */
int pt_pelvimetry_preset(int type, pt_pelvimetry *p);
/* Type by name ("gynecoid", ...); returns the type or PT_ENOENT. */
int pt_pelvis_type_from_name(const char *name);
const char *pt_pelvis_type_name(int type);
/* Reads one preset from a presets file of the assets/anatomy/pelvimetry-presets.json form. */
int pt_pelvimetry_preset_load(const char *path, const char *name, pt_pelvimetry *p, char *err, size_t errsz);

/* Builds the four bones from pelvimetry (about 15,000 triangles in all) and measures them.
 * Returns 0, or a negative PT_E code with a message in err; *out is then zeroed. */
int pt_anatomy_pelvis_procedural(const pt_pelvimetry *p, pt_pelvis *out, char *err, size_t errsz);

/* The credit the Visible Human Female pelvis's licence (CC BY 4.0) asks of anything that ships or
 * shows its meshes, or meshes made from them. */
#define PT_VHF_CREDIT                                                                                   \
    "Pelvis: Kristen Browne, Heidi Schlehlein, \"3D Reference Organ for Pelvis, Female v1.2\", HuBMAP, " \
    "2022, https://doi.org/10.48539/HBM427.CCRP.887, CC BY 4.0; from the Visible Human Project of the "  \
    "U.S. National Library of Medicine"

/* Loads the Visible Human Female pelvis from dir: the four OBJ parts (decimated: the *_12k.obj
 * versions) when present, otherwise the public release VH_F_Pelvis.glb. Decimated without the
 * *_12k.obj parts, the full meshes are decimated here (the hip bones and sacrum to those parts'
 * budgets; the coccyx kept whole). dir NULL: pt_anatomy_dir(). Errors as
 * pt_anatomy_pelvis_procedural. */
int pt_anatomy_pelvis_vhf(const char *dir, int decimated, pt_pelvis *out, char *err, size_t errsz);

/* The anatomy directory: $PARTUS_ANATOMY_DIR, else assets/anatomy/vhf or ../shared/anatomy/vhf-pelvis
 * relative to root (NULL: the working directory), the first that exists; NULL when none does.
 * Writes into buf. */
const char *pt_anatomy_dir(const char *root, char *buf, size_t bufsz);

/* Finds the landmarks of four bone meshes given in a standing frame (+y superior, +z anterior,
 * +x left), the transform into the pelvis frame, and moves the meshes and landmarks into it;
 * then measures. Used by both pelvis sources. Returns 0 or PT_EINVAL with a message. */
int pt_anatomy_pelvis_frame(pt_pelvis *pv, char *err, size_t errsz);

/* Measures pelvimetry from the meshes and landmarks of a pelvis already in the pelvis frame. */
void pt_anatomy_pelvimetry(const pt_pelvis *pv, pt_pelvimetry *out, pt_pelvimetry_extra *extra);

void pt_anatomy_pelvis_free(pt_pelvis *pv);

#endif
