/* The pelvic floor of the procedural gynecoid pelvis held at its bony attachments and loaded by
 * its own weight along -y (the scenarios' gravity), at the thesis's material (K = 1 MPa,
 * G = 66 kPa, rho = 1000 kg/m^3), solved to static equilibrium by Newton (pt_implicit_static):
 * it sags by a fraction of a millimetre (its own 65 g only) and no element inverts. A second
 * method bounds the answer from below: the same load on a bar of the sheet's thickness clamped at
 * both ends across the 4 cm from the wall to the hiatus, the stiffest way the sheet could carry it
 * (the sheet's inner edge is free, so it sags more). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "partus/anatomy_tissue.h"
#include "partus/tled.h"

static void sag(int full)
{
    pt_pelvimetry p;
    pt_pelvis pv;
    char err[512];
    pt_pelvimetry_preset(PTT_GYNECOID, &p);
    CHECK_MSG(pt_anatomy_pelvis_procedural(&p, &pv, err, sizeof err) == 0, "%s", err);
    pt_tetmesh mesh;
    int *fixed, nfixed;
    CHECK_MSG(pt_anatomy_tissue(&pv, PTT_TISSUE_PELVIC_FLOOR, full, &mesh, &fixed, &nfixed, err, sizeof err) == 0, "%s", err);
    pt_anatomy_pelvis_free(&pv);
    pt_tled_def def = pt_tled_default_def();
    def.fixed = fixed;
    def.nfixed = nfixed;
    /* Gravity as nodal loads: a quarter of each element's weight on each of its corners. */
    pt_tled_nodal_load *load = calloc((size_t)mesh.nnode, sizeof *load);
    double weight = 0;
    for (int n = 0; n < mesh.nnode; n++) load[n].node = n;
    for (int e = 0; e < mesh.nelem; e++) {
        const int *c = mesh.elem + 4 * e;
        double v = pt_tet_signed_volume(mesh.node + 3 * c[0], mesh.node + 3 * c[1], mesh.node + 3 * c[2], mesh.node + 3 * c[3]);
        for (int a = 0; a < 4; a++) load[c[a]].force[1] -= 0.25 * v * def.material.density * 9.81;
        weight += v * def.material.density * 9.81;
    }
    def.loads = load;
    def.nloads = mesh.nnode;
    pt_tled_model m;
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    pt_tled_state s;
    CHECK_EQ_INT(pt_tled_state_init(&m, &s), 0);
    pt_implicit *im = pt_implicit_create(&m, err, sizeof err);
    CHECK_MSG(im != NULL, "%s", err);
    pt_implicit_report rep;
    int rc = pt_implicit_static(&m, im, &s, NULL, &rep, err, sizeof err);
    CHECK_MSG(rc == 0, "%s", err);
    double umax = 0, umean = 0, uy = 0;
    for (int n = 0; n < m.nnode; n++) {
        double u = sqrt(s.u[3 * n] * s.u[3 * n] + s.u[3 * n + 1] * s.u[3 * n + 1] + s.u[3 * n + 2] * s.u[3 * n + 2]);
        umax = fmax(umax, u);
        umean += u / m.nnode;
        uy = fmin(uy, s.u[3 * n + 1]);
    }
    double *fe = malloc(sizeof(double) * 12 * (size_t)m.nelem), *fint = malloc(sizeof(double) * 3 * (size_t)m.nnode);
    int inverted = pt_tled_internal_forces(&m, s.u, fe, fint);
    /* Bar clamped at both ends, span L = 4 cm (wall to hiatus), depth t = 9 mm, E = 9KG/(3K+G):
     * midspan w = q L^4 / (384 E I) per unit width with q = rho g t, I = t^3 / 12. */
    double K = def.material.bulk, G = def.material.shear, E = 9 * K * G / (3 * K + G), t = 0.009, L = 0.04;
    double w_bar = def.material.density * 9.81 * t * pow(L, 4) / (384 * E * t * t * t / 12);
    printf("  %s: %d tetrahedra, %d fixed nodes, weight %.3f N; sag: largest %.2f mm (down %.2f mm), mean %.2f mm;"
           " clamped bar %.2f mm; %d Newton iterations, %d inverted elements\n",
           full ? "full" : "coarse", m.nelem, nfixed, weight, 1e3 * umax, -1e3 * uy, 1e3 * umean, 1e3 * w_bar,
           rep.iterations, inverted);
    /* Stated bound: more than the clamped bar, less than 1 mm. */
    CHECK_MSG(umax > w_bar && umax < 0.001, "sag %.2f mm", 1e3 * umax);
    CHECK_EQ_INT(inverted, 0);
    free(fe);
    free(fint);
    free(load);
    free(fixed);
    pt_implicit_free(im);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

static void coarse_sags_a_little(void) { sag(0); }
static void full_sags_a_little(void) { sag(1); }

CHECK_MAIN("pelvic_floor_sag", CASE(coarse_sags_a_little), CASE(full_sags_a_little))
