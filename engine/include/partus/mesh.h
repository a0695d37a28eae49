/* Meshes for soft tissue: tetrahedral volume meshes and triangle surface meshes, their readers
 * (Gmsh MSH 2.2/4.1 ASCII, Abaqus INP, legacy VTK, STL, OBJ), writers (VTU + PVD, Abaqus INP)
 * and a structured generator (boxes and parametric sheets split into tetrahedra).
 *
 * Every function returning int returns 0 on success and -1 on failure; a failure fills
 * (err, errsz) with a message naming the format and the line (text) or byte offset (binary)
 * and leaves the output struct zeroed. Meshes own their arrays; free them with *_free. */
#ifndef PARTUS_MESH_H
#define PARTUS_MESH_H

#include <stddef.h>

/* Linear 4-node tetrahedra. */
typedef struct {
    int nnode;
    int nelem;
    double *node; /* nnode x 3, m */
    int *elem;    /* nelem x 4, 0-based node indices */
} pt_tetmesh;

/* Triangles. */
typedef struct {
    int nvert;
    int ntri;
    double *vert; /* nvert x 3, m */
    int *tri;     /* ntri x 3, 0-based vertex indices, counter-clockwise seen from outside */
} pt_surfmesh;

/* Hard limits the readers enforce so that a hostile file cannot exhaust memory. */
#define PT_MESH_MAX_NODES 20000000
#define PT_MESH_MAX_ELEMS 50000000

int pt_tetmesh_alloc(pt_tetmesh *m, int nnode, int nelem); /* arrays zeroed */
void pt_tetmesh_free(pt_tetmesh *m);
int pt_surfmesh_alloc(pt_surfmesh *m, int nvert, int ntri);
void pt_surfmesh_free(pt_surfmesh *m);

/* Signed volume of tetrahedron (a, b, c, d): positive when d lies on the side of the
 * triangle (a, b, c) towards which its counter-clockwise normal points. m^3. */
double pt_tet_signed_volume(const double *a, const double *b, const double *c, const double *d);

/* Checks indices, repeated nodes and volumes: an element whose volume is not positive or
 * smaller than rel_tol times its longest edge cubed is reported by index. */
int pt_tetmesh_check(const pt_tetmesh *m, double rel_tol, char *err, size_t errsz);

/* Renumbers m for memory locality: nodes in reverse Cuthill-McKee order, elements in the order
 * of their lowest node, each element's corners in their order. new_of_old (m->nnode) receives
 * each node's new index. Returns 0, or -1 out of memory with m unchanged. */
int pt_tetmesh_reorder(pt_tetmesh *m, int *new_of_old);

/* The boundary faces (faces used by one element), oriented outwards. out->vert is a copy of
 * m->node, so triangle indices are mesh node indices. */
int pt_tetmesh_boundary(const pt_tetmesh *m, pt_surfmesh *out, char *err, size_t errsz);

/* ---- readers: from memory (the fuzz targets call these) and from a file by extension ---- */
int pt_mesh_read_msh(const char *buf, size_t len, pt_tetmesh *out, char *err, size_t errsz);
int pt_mesh_read_inp(const char *buf, size_t len, pt_tetmesh *out, char *err, size_t errsz);
int pt_mesh_read_vtk(const char *buf, size_t len, pt_tetmesh *out, char *err, size_t errsz);
int pt_mesh_read_stl(const char *buf, size_t len, pt_surfmesh *out, char *err, size_t errsz);
int pt_mesh_read_obj(const char *buf, size_t len, pt_surfmesh *out, char *err, size_t errsz);
/* .msh, .inp, .vtk */
int pt_mesh_load_tet(const char *path, pt_tetmesh *out, char *err, size_t errsz);
/* .stl, .obj */
int pt_mesh_load_surface(const char *path, pt_surfmesh *out, char *err, size_t errsz);

/* ---- writers ---- */
/* Abaqus INP with *NODE and *ELEMENT, TYPE=C3D4 (1-based ids). */
int pt_mesh_write_inp(const char *path, const pt_tetmesh *m, char *err, size_t errsz);
/* VTU (XML unstructured grid, ASCII) of the deformed mesh: points at node + disp (disp may be
 * NULL), point data "displacement" (when disp is given). */
int pt_mesh_write_vtu(const char *path, const pt_tetmesh *m, const double *disp, char *err, size_t errsz);

/* A VTU time series: frames DIR/NAME_00000.vtu, ... and the index DIR/NAME.pvd for ParaView,
 * rewritten after every frame so it is always complete. */
typedef struct {
    char dir[512];
    char name[128];
    int nframes;
    int capacity;
    double *times; /* nframes, s */
} pt_vtu_series;
int pt_vtu_series_open(pt_vtu_series *s, const char *dir, const char *name, char *err, size_t errsz);
int pt_vtu_series_add(pt_vtu_series *s, const pt_tetmesh *m, const double *disp, double time,
                      char *err, size_t errsz);
void pt_vtu_series_close(pt_vtu_series *s);

/* ---- structured generator ---- */
typedef enum {
    PTT_SPLIT5 = 5, /* five tetrahedra per cell, alternating so that faces match */
    PTT_SPLIT6 = 6  /* six tetrahedra around the cell diagonal (Kuhn) */
} ptt_split;

/* The box [lo, hi] with nx x ny x nz cells. Node (i, j, k) has index i + (nx+1)(j + (ny+1)k). */
int pt_mesh_box(pt_tetmesh *out, const double lo[3], const double hi[3], int nx, int ny, int nz,
                ptt_split split, char *err, size_t errsz);

/* A surface point for parameters (u, v) in [0, 1]^2. */
typedef void (*ptf_surface)(double u, double v, void *user, double out[3]);
/* A sheet of the given thickness centred on a parametric surface: nu x nv cells over the
 * surface, nlayer cells through the thickness along the surface normal. */
int pt_mesh_sheet(pt_tetmesh *out, ptf_surface surface, void *user, int nu, int nv, int nlayer,
                  double thickness, ptt_split split, char *err, size_t errsz);

#endif
