/* A soft tissue as a scenario describes it, and building its TLED model. The scenario's
 * "tissues" array holds objects like
 *   {"name": "pelvic_floor", "mesh": "assets/pf.msh"     (or "box" or "anatomy", below),
 *    "density_kg_m3": 1000, "bulk_pa": 1e6, "shear_pa": 66e3, "damping_per_s": 0,
 *    "element": "linear" | "anp",                                the tetrahedron (below)
 *    "safety": 0.9, "target_dt_s": 0, "mass_scaling": "uniform" | "selective",
 *    "fix_plane": {"normal": [0, 1, 0], "offset_m": 0},          nodes with n . x <= offset
 *    "fix_surface": "bone.stl", "fix_distance_m": 0.002,        nodes near a bone surface
 *    "friction": 0.1, "contact_bodies": ["head", "trunk"]}       tissue-body contact
 * with exactly one of
 *   "mesh": a .msh, .inp or .vtk file;
 *   "box": {"lo_m": [x, y, z], "hi_m": [x, y, z], "cells": [nx, ny, nz], "split": 5 or 6};
 *   "anatomy": {"kind": "pelvic_floor" | "sacrospinous" | "cervix",
 *               "pelvis": "gynecoid" (default) | "android" | "anthropoid" | "platypelloid" | "vhf",
 *               "resolution": "coarse" (default) | "full", "decimated": false}
 *     generated around that pelvis in the pelvis frame (pt_anatomy_tissue; "vhf" is read from
 *     the anatomy directory, its 12k-triangle parts when decimated); the generator's attachment
 *     nodes are held fixed, besides any fix_plane and fix_surface nodes.
 * Without "contact_bodies" every moving body with a shape touches the tissue. "element" is
 * "linear" (default, the standard tetrahedron) or "anp", the average nodal pressure tetrahedron
 * (ptt_tled_element), which does not lock as the tissue nears incompressibility (bulk_pa many
 * times shear_pa; the thesis's 1 MPa and 66 kPa are nu = 0.467). */
#ifndef PARTUS_SPEC_TISSUE_H
#define PARTUS_SPEC_TISSUE_H

#include <jansson.h>

#include "anatomy_source.h"
#include "partus/tled.h"
#include "spec_read.h"
#include "partus/model.h"

#define PT_TISSUE_MAX_BODY 8

typedef struct {
    char name[32];
    char mesh_file[256];   /* "" when the mesh is generated */
    int anatomy_kind;      /* ptt_tissue_kind, or -1 for a file or box */
    int anatomy_pelvis;    /* a ptt_pelvis_type or ANAT_SOURCE_VHF */
    int anatomy_full;      /* full resolution */
    int anatomy_decimated; /* VHF from its decimated parts */
    double box_lo[3], box_hi[3]; /* m */
    int cells[3];
    int split;             /* 5 or 6 */
    pt_tled_material material;
    double damping;        /* 1/s */
    ptt_tled_element element;
    double safety;
    double target_dt;      /* s, 0: no mass scaling */
    ptt_tled_mass_scaling mass_scaling;
    int has_fix_plane;
    double fix_normal[3];  /* unit */
    double fix_offset;     /* m */
    char fix_surface[256]; /* "" for none */
    double fix_distance;   /* m */
    double friction;       /* Coulomb coefficient against the bodies */
    int ncontact;          /* -1: every moving body with a shape */
    char contact[PT_TISSUE_MAX_BODY][PT_NAME_LEN];
} spec_tissue;

/* Reads one tissue object at path (e.g. "tissues[0]"); problems go to e, each naming its path. */
void spec_read_tissue(json_t *o, const char *path, spec_tissue *t, spec_errors *e);

/* Loads or generates the mesh (taking the pelvis an anatomy entry names from pelves) and
 * compiles the model (both owned by the caller afterwards). Returns 0, or -1 with a message
 * naming the tissue. */
int tissue_build(const spec_tissue *t, anat_pelves *pelves, pt_tetmesh *mesh, pt_tled_model *m, char *err,
                 size_t errsz);

#endif
