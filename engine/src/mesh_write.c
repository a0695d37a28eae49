/* Mesh writers: Abaqus INP, VTU (XML unstructured grid, ASCII) and a VTU series with its PVD
 * index; and loading meshes from files by extension. */
#include "partus/mesh.h"
#include "mesh_util.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int finish(FILE *f, const char *path, char *err, size_t errsz)
{
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        ptu_mesh_errf(err, errsz, "%s: write failed", path);
        return -1;
    }
    return 0;
}

int pt_mesh_write_inp(const char *path, const pt_tetmesh *m, char *err, size_t errsz)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        ptu_mesh_errf(err, errsz, "%s: %s", path, strerror(errno));
        return -1;
    }
    fprintf(f, "*HEADING\nPartus tetrahedral mesh\n*NODE\n");
    for (int n = 0; n < m->nnode; n++)
        fprintf(f, "%d, %.17g, %.17g, %.17g\n", n + 1, m->node[3 * n], m->node[3 * n + 1], m->node[3 * n + 2]);
    fprintf(f, "*ELEMENT, TYPE=C3D4, ELSET=ALL\n");
    for (int e = 0; e < m->nelem; e++)
        fprintf(f, "%d, %d, %d, %d, %d\n", e + 1, m->elem[4 * e] + 1, m->elem[4 * e + 1] + 1, m->elem[4 * e + 2] + 1,
                m->elem[4 * e + 3] + 1);
    return finish(f, path, err, errsz);
}

int pt_mesh_write_vtu(const char *path, const pt_tetmesh *m, const double *disp, char *err, size_t errsz)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        ptu_mesh_errf(err, errsz, "%s: %s", path, strerror(errno));
        return -1;
    }
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
               "<UnstructuredGrid>\n<Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n",
            m->nnode, m->nelem);
    if (disp) {
        fprintf(f, "<PointData Vectors=\"displacement\">\n<DataArray type=\"Float64\" Name=\"displacement\" "
                   "NumberOfComponents=\"3\" format=\"ascii\">\n");
        for (int n = 0; n < m->nnode; n++) fprintf(f, "%.9g %.9g %.9g\n", disp[3 * n], disp[3 * n + 1], disp[3 * n + 2]);
        fprintf(f, "</DataArray>\n</PointData>\n");
    }
    fprintf(f, "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (int n = 0; n < m->nnode; n++) {
        const double *x = m->node + 3 * n, *u = disp ? disp + 3 * n : NULL;
        fprintf(f, "%.12g %.12g %.12g\n", x[0] + (u ? u[0] : 0), x[1] + (u ? u[1] : 0), x[2] + (u ? u[2] : 0));
    }
    fprintf(f, "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
    for (int e = 0; e < m->nelem; e++)
        fprintf(f, "%d %d %d %d\n", m->elem[4 * e], m->elem[4 * e + 1], m->elem[4 * e + 2], m->elem[4 * e + 3]);
    fprintf(f, "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
    for (int e = 0; e < m->nelem; e++) fprintf(f, "%d\n", 4 * (e + 1));
    fprintf(f, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for (int e = 0; e < m->nelem; e++) fprintf(f, "10\n");
    fprintf(f, "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    return finish(f, path, err, errsz);
}

int pt_vtu_series_open(pt_vtu_series *s, const char *dir, const char *name, char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    if (strlen(dir) >= sizeof s->dir || strlen(name) >= sizeof s->name || !name[0] || strchr(name, '/')) {
        ptu_mesh_errf(err, errsz, "vtu series: directory or name too long, or the name is empty or has a '/'");
        return -1;
    }
    strcpy(s->dir, dir);
    strcpy(s->name, name);
    return 0;
}

static int write_pvd(const pt_vtu_series *s, char *err, size_t errsz)
{
    char path[700], tmp[710];
    snprintf(path, sizeof path, "%s/%s.pvd", s->dir, s->name);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) {
        ptu_mesh_errf(err, errsz, "%s: %s", tmp, strerror(errno));
        return -1;
    }
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
               "<Collection>\n");
    for (int k = 0; k < s->nframes; k++)
        fprintf(f, "<DataSet timestep=\"%.9g\" group=\"\" part=\"0\" file=\"%s_%05d.vtu\"/>\n", s->times[k], s->name, k);
    fprintf(f, "</Collection>\n</VTKFile>\n");
    if (finish(f, tmp, err, errsz) != 0) return -1;
    /* Replaced in one step so a reader never sees half an index. */
    if (rename(tmp, path) != 0) {
        ptu_mesh_errf(err, errsz, "%s: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

int pt_vtu_series_add(pt_vtu_series *s, const pt_tetmesh *m, const double *disp, double time, char *err, size_t errsz)
{
    if (s->nframes == s->capacity) {
        int cap = s->capacity ? 2 * s->capacity : 64;
        double *t = realloc(s->times, (size_t)cap * sizeof *t);
        if (!t) {
            ptu_mesh_errf(err, errsz, "vtu series: out of memory");
            return -1;
        }
        s->times = t;
        s->capacity = cap;
    }
    char path[700];
    snprintf(path, sizeof path, "%s/%s_%05d.vtu", s->dir, s->name, s->nframes);
    if (pt_mesh_write_vtu(path, m, disp, err, errsz) != 0) return -1;
    s->times[s->nframes++] = time;
    if (write_pvd(s, err, errsz) != 0) {
        s->nframes--;
        return -1;
    }
    return 0;
}

void pt_vtu_series_close(pt_vtu_series *s)
{
    free(s->times);
    memset(s, 0, sizeof *s);
}

static const char *extension(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    return dot && (!slash || dot > slash) ? dot + 1 : "";
}

int pt_mesh_load_tet(const char *path, pt_tetmesh *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    const char *ext = extension(path);
    int (*reader)(const char *, size_t, pt_tetmesh *, char *, size_t) =
        strcasecmp(ext, "msh") == 0 ? pt_mesh_read_msh
        : strcasecmp(ext, "inp") == 0 ? pt_mesh_read_inp
        : strcasecmp(ext, "vtk") == 0 ? pt_mesh_read_vtk
                                      : NULL;
    if (!reader) {
        ptu_mesh_errf(err, errsz, "%s: unknown tetrahedral mesh extension (msh, inp or vtk)", path);
        return -1;
    }
    size_t len;
    char *buf = ptu_mesh_read_file(path, &len, err, errsz);
    if (!buf) return -1;
    char msg[400];
    int rc = reader(buf, len, out, msg, sizeof msg);
    if (rc != 0) ptu_mesh_errf(err, errsz, "%s: %s", path, msg);
    free(buf);
    return rc;
}

int pt_mesh_load_surface(const char *path, pt_surfmesh *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    const char *ext = extension(path);
    int (*reader)(const char *, size_t, pt_surfmesh *, char *, size_t) =
        strcasecmp(ext, "stl") == 0 ? pt_mesh_read_stl : strcasecmp(ext, "obj") == 0 ? pt_mesh_read_obj : NULL;
    if (!reader) {
        ptu_mesh_errf(err, errsz, "%s: unknown surface mesh extension (stl or obj)", path);
        return -1;
    }
    size_t len;
    char *buf = ptu_mesh_read_file(path, &len, err, errsz);
    if (!buf) return -1;
    char msg[400];
    int rc = reader(buf, len, out, msg, sizeof msg);
    if (rc != 0) ptu_mesh_errf(err, errsz, "%s: %s", path, msg);
    free(buf);
    return rc;
}
