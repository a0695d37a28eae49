/* Tissue node projection: nodes inside a sphere end on its surface, friction keeps or shortens
 * their slip as Coulomb's law says, the reaction on the body is minus the sum of m dx / dt^2,
 * an ellipsoid set symmetrically on a symmetric sheet moves it symmetrically, a closed mesh
 * (the head's own shape) projects like the convex shape it tessellates, and the projection
 * shared among threads gives the serial one's result bit for bit. */
#include <omp.h>
#include <string.h>

#include "check.h"
#include "contact_tissue.h"

enum { NX = 21, NN = NX * NX * 3 };
static double x[3 * NN], x0[3 * NN], xp[3 * NN], mass[NN];
static unsigned char fixed[NN];

/* A 3-layer sheet of nodes, 2 mm apart, its top at y = 0. */
static void sheet(void)
{
    int k = 0;
    for (int l = 0; l < 3; l++)
        for (int i = 0; i < NX; i++)
            for (int j = 0; j < NX; j++, k++) {
                x[3 * k] = 0.002 * (i - NX / 2);
                x[3 * k + 1] = -0.002 * l;
                x[3 * k + 2] = 0.002 * (j - NX / 2);
                mass[k] = 1e-4 * (1 + k % 3);
                fixed[k] = l == 2;
            }
    memcpy(x0, x, sizeof x);
    memcpy(xp, x, sizeof x);
}

static void sphere_pushes_nodes_to_its_surface(void)
{
    sheet();
    double r = 0.02, dt = 1e-3;
    pt_convex s = {.type = PTT_CONVEX_SPHERE, .size = {r}};
    pt_vec3 c = {0.0007, r - 0.003, -0.0004}; /* 3 mm into the sheet */
    pt_tissue_body b = {&s, NULL, NULL, NULL, c, ptu_q_identity(), {c, {0, 0, 0}, {0, 0, 0}}};
    pt_tissue_contact_params p = {0};
    pt_wrench w = {{0, 0, 0}, {0, 0, 0}};
    int n = ptu_tissue_project(&p, &b, NN, x, xp, mass, fixed, dt, &w);
    int inside = 0;
    pt_vec3 fsum = {0, 0, 0};
    for (int k = 0; k < NN; k++) {
        pt_vec3 a = ptu_v3_load(x0 + 3 * k), e = ptu_v3_load(x + 3 * k);
        int was_in = ptu_v3_norm(ptu_v3_sub(a, c)) < r && !fixed[k];
        inside += was_in;
        if (was_in) CHECK_NEAR(ptu_v3_norm(ptu_v3_sub(e, c)), r, 1e-9);
        else CHECK_NEAR(ptu_v3_norm(ptu_v3_sub(e, a)), 0, 0);
        fsum = ptu_v3_madd(fsum, ptu_v3_sub(e, a), -mass[k] / (dt * dt));
    }
    CHECK_EQ_INT(n, inside);
    CHECK(n > 10);
    CHECK_NEAR(ptu_v3_norm(ptu_v3_sub(w.force, fsum)), 0, 1e-9);
    CHECK(w.force.y > 0); /* the sheet pushes the sphere up */
    /* Radial corrections pass through the centre: no torque about it. */
    CHECK_NEAR(ptu_v3_norm(w.torque), 0, 1e-9 * ptu_v3_norm(w.force));
}

/* One node 1 mm inside a resting box's bottom face that slid 0.2 mm along it during the step. */
static void friction_sticks_and_slips(void)
{
    const double mus[2] = {0.5, 0.1};
    for (int t = 0; t < 2; t++) {
        pt_convex s = {.type = PTT_CONVEX_BOX, .size = {0.05, 0.05, 0.05}};
        pt_vec3 c = {0, 0.05 - 0.001, 0};
        pt_tissue_body b = {&s, NULL, NULL, NULL, c, ptu_q_identity(), {c, {0, 0, 0}, {0, 0, 0}}};
        double xn[3] = {0.01, 0, 0.02}, xo[3] = {0.01 - 0.0002, 0, 0.02}, m1 = 1e-3;
        pt_tissue_contact_params p = {mus[t]};
        pt_wrench w = {{0, 0, 0}, {0, 0, 0}};
        CHECK_EQ_INT(ptu_tissue_project(&p, &b, 1, xn, xo, &m1, NULL, 1e-3, &w), 1);
        CHECK_NEAR(xn[1], -0.001, 1e-12);
        /* stick: back to where it was along the face; slip: 0.2 mm less mu x 1 mm */
        CHECK_NEAR(xn[0], t == 0 ? 0.0098 : 0.01 - 0.0001, 1e-12);
        CHECK_NEAR(xn[2], 0.02, 1e-15);
        CHECK_NEAR(w.force.y, 1e-3 * 0.001 / 1e-6, 1e-9);
    }
    /* A surface moving with the node is no slip at all: nothing to undo. */
    pt_convex s = {.type = PTT_CONVEX_BOX, .size = {0.05, 0.05, 0.05}};
    pt_vec3 c = {0, 0.05 - 0.001, 0};
    pt_tissue_body b = {&s, NULL, NULL, NULL, c, ptu_q_identity(), {c, {0.2, 0, 0}, {0, 0, 0}}};
    double xn[3] = {0.01, 0, 0.02}, xo[3] = {0.01 - 0.0002, 0, 0.02}, m1 = 1e-3;
    pt_tissue_contact_params p = {0.5};
    pt_wrench w = {{0, 0, 0}, {0, 0, 0}};
    ptu_tissue_project(&p, &b, 1, xn, xo, &m1, NULL, 1e-3, &w);
    CHECK_NEAR(xn[0], 0.01, 1e-12);
}

/* The head's ellipsoid, flexed about x and pressed 4 mm into the sheet, which is symmetric about
 * x = 0: the nodes move to mirror images of each other, and the sheet gives the head no twist
 * about the canal's axis (y) and no turn about z. libccd's MPR directions, used here before,
 * put mirrored nodes 0.21 mm from each other's mirror images and gave the head 0.009 N m about y
 * and 0.059 N m about z (0.45 N m about x). The midline nodes' closest points are nearly two
 * (the head is narrowest across), which sets the tolerance. */
static void mirrored_nodes_move_to_mirrored_places(void)
{
    sheet();
    for (int k = 0; k < NN; k++) mass[k] = 2e-4;
    pt_convex e = {.type = PTT_CONVEX_ELLIPSOID, .size = {0.047, 0.0575, 0.0475}};
    pt_quat q = ptu_q_axis_angle(ptu_v3(1, 0, 0), 0.6);
    pt_vec3 c = ptu_v3(0, 0.0475 - 0.004, 0.001);
    pt_tissue_body b = {&e, NULL, NULL, NULL, c, q, {c, {0, 0, 0}, {0, 0, 0}}};
    pt_tissue_contact_params p = {0};
    pt_wrench w = {{0, 0, 0}, {0, 0, 0}};
    int n = ptu_tissue_project(&p, &b, NN, x, xp, mass, fixed, 1e-3, &w);
    CHECK(n > 10);
    double worst = 0;
    for (int l = 0; l < 3; l++)
        for (int i = 0; i < NX; i++)
            for (int j = 0; j < NX; j++) {
                const double *a = x + 3 * ((l * NX + i) * NX + j), *m = x + 3 * ((l * NX + NX - 1 - i) * NX + j);
                worst = fmax(worst, ptu_v3_norm(ptu_v3_sub(ptu_v3(a[0], a[1], a[2]), ptu_v3(-m[0], m[1], m[2]))));
            }
    CHECK_MSG(worst < 1e-8, "mirrored nodes %g m from mirror images", worst);
    double scale = ptu_v3_norm(w.force) * 0.05;
    CHECK_MSG(fabs(w.torque.y) < 1e-9 * scale && fabs(w.torque.z) < 1e-9 * scale, "torque %g %g %g N m", w.torque.x,
              w.torque.y, w.torque.z);
}

/* The head's own mesh against the ellipsoid it tessellates: the same nodes are projected, to
 * places that agree within the tessellation's sag. */
static void mesh_body_matches_convex(void)
{
    double a = 0.047, bb = 0.05, cc = 0.0575;
    pt_trimesh m;
    pt_bvh t;
    CHECK_EQ_INT(ptu_trimesh_ellipsoid(&m, a, bb, cc, 96, 48), 0);
    CHECK_EQ_INT(ptu_bvh_build(&t, &m, NULL, 0), 0);
    pt_convex e = {.type = PTT_CONVEX_ELLIPSOID, .size = {a, bb, cc}};
    pt_quat q = ptu_q_axis_angle(ptu_v3_normalize(ptu_v3(1, 0, 1)), 0.3);
    pt_vec3 c = ptu_v3(0.001, bb - 0.004, 0.002);
    pt_tissue_contact_params p = {0};
    sheet();
    double xm[3 * NN];
    memcpy(xm, x, sizeof x);
    pt_tissue_body bc = {&e, NULL, NULL, NULL, c, q, {c, {0, 0, 0}, {0, 0, 0}}};
    pt_tissue_body bm = {NULL, &m, &t, NULL, c, q, {c, {0, 0, 0}, {0, 0, 0}}};
    pt_wrench wc = {{0, 0, 0}, {0, 0, 0}}, wm = {{0, 0, 0}, {0, 0, 0}};
    int nc = ptu_tissue_project(&p, &bc, NN, x, xp, mass, fixed, 1e-3, &wc);
    int nm = ptu_tissue_project(&p, &bm, NN, xm, xp, mass, fixed, 1e-3, &wm);
    double sag = fmax(a, cc) * (1 - cos(PT_PI / 48));
    CHECK(nc > 10);
    CHECK_MSG(abs(nc - nm) <= nc / 10, "convex %d, mesh %d nodes", nc, nm);
    double worst = 0;
    for (int k = 0; k < NN; k++) worst = fmax(worst, ptu_v3_norm(ptu_v3_sub(ptu_v3_load(x + 3 * k), ptu_v3_load(xm + 3 * k))));
    CHECK_MSG(worst < 4 * sag, "largest difference %g m, sag %g m", worst, sag);
    CHECK_REL(wm.force.y, wc.force.y, 0.1);
    /* With the distance field as a filter the result is the same, node for node. */
    pt_sdf sdf;
    CHECK_EQ_INT(ptu_sdf_build(&sdf, &m, &t, 0.004, NULL, 0), 0);
    double xs[3 * NN];
    sheet();
    memcpy(xs, x, sizeof x);
    pt_tissue_body bs = bm;
    bs.sdf = &sdf;
    pt_wrench ws = {{0, 0, 0}, {0, 0, 0}};
    CHECK_EQ_INT(ptu_tissue_project(&p, &bs, NN, xs, xp, mass, fixed, 1e-3, &ws), nm);
    CHECK(memcmp(xs, xm, sizeof xs) == 0);
    ptu_sdf_free(&sdf);
    ptu_bvh_free(&t);
    ptu_trimesh_free(&m);
}

/* The distance field against the analytic one of a sphere, and its lower bound below the truth. */
static void distance_field_of_sphere(void)
{
    double r = 0.05;
    pt_trimesh m;
    pt_bvh t;
    pt_sdf s;
    CHECK_EQ_INT(ptu_trimesh_ellipsoid(&m, r, r, r, 64, 32), 0);
    CHECK_EQ_INT(ptu_bvh_build(&t, &m, NULL, 0), 0);
    CHECK_EQ_INT(ptu_sdf_build(&s, &m, &t, 0.005, NULL, 0), 0);
    double sag = r * (1 - cos(PT_PI / 32));
    unsigned seed = 5;
    for (int i = 0; i < 500; i++) {
        double p[3];
        for (int k = 0; k < 3; k++) {
            seed = seed * 1664525u + 1013904223u;
            p[k] = 0.055 * ((seed >> 8) / 8388608.0 - 1); /* inside the grid: bounds + 2 h */
        }
        double exact = ptu_v3_norm(ptu_v3_load(p)) - r;
        /* trilinear error ~ h^2 / (8 R) near a sphere of radius R, plus the tessellation */
        CHECK_NEAR(ptu_sdf_sample(&s, p), exact, sag + 0.005 * 0.005 / (8 * 0.02) + 1e-4);
        CHECK(ptu_sdf_lower_bound(&s, p) <= exact + sag);
    }
    double far[3] = {1, 0, 0};
    CHECK(isinf(ptu_sdf_sample(&s, far)) && isinf(ptu_sdf_lower_bound(&s, far)));
    char err[128];
    pt_sdf bad;
    CHECK(ptu_sdf_build(&bad, &m, &t, 1e-5, err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "grid points"), "error: %s", err);
    ptu_sdf_free(&s);
    ptu_bvh_free(&t);
    ptu_trimesh_free(&m);
}

/* A slab of 4440 nodes (above the parallel threshold) pressed by an ellipsoid, a box, the
 * ellipsoid's mesh and that mesh with a distance field, each moving and turned. The projection
 * of displacements on two threads, summed afterwards in node order, moves the same nodes to the
 * same places and gives the same wrench to the last bit as on one thread; given positions (no
 * reference), it is the serial position loop's answer, and its flags name the nodes it moved. */
static void parallel_projection_matches_serial_bit_for_bit(void)
{
    enum { SX = 37, SY = 4, SZ = 30, SN = SX * SY * SZ };
    static double y0[3 * SN], ya[3 * SN], yb[3 * SN], yprev[3 * SN], m[SN], ref[3 * SN], ua[3 * SN], ub[3 * SN],
        uprev[3 * SN];
    static unsigned char fix[SN], projected[SN], projected1[SN];
    static pt_wrench reaction[SN];
    CHECK(SN >= PT_TISSUE_PROJECT_PARALLEL_MIN_NODES);
    int k = 0;
    for (int i = 0; i < SX; i++)
        for (int j = 0; j < SY; j++)
            for (int l = 0; l < SZ; l++, k++) {
                y0[3 * k] = 0.12 * (i / 36.0 - 0.5);
                y0[3 * k + 1] = -0.015 * j / 3.0;
                y0[3 * k + 2] = 0.10 * (l / 29.0 - 0.5);
                yprev[3 * k] = y0[3 * k] + 1e-4 * ((k * 7) % 13 - 6);
                yprev[3 * k + 1] = y0[3 * k + 1] + 2e-4;
                yprev[3 * k + 2] = y0[3 * k + 2] - 1e-4 * ((k * 5) % 11 - 5);
                m[k] = 1e-4 * (1 + k % 7);
                fix[k] = k % 17 == 0;
            }
    /* A reference 3 mm below and displacements that bring the nodes back. */
    for (int i = 0; i < 3 * SN; i++) {
        ref[i] = y0[i] - (i % 3 == 1 ? 0.003 : 0.0);
        uprev[i] = yprev[i] - ref[i];
    }
    pt_convex e = {.type = PTT_CONVEX_ELLIPSOID, .size = {0.047, 0.05, 0.0575}};
    pt_convex bx = {.type = PTT_CONVEX_BOX, .size = {0.03, 0.02, 0.04}};
    pt_trimesh mesh;
    pt_bvh t;
    pt_sdf sdf;
    CHECK_EQ_INT(ptu_trimesh_ellipsoid(&mesh, 0.047, 0.05, 0.0575, 96, 48), 0);
    CHECK_EQ_INT(ptu_bvh_build(&t, &mesh, NULL, 0), 0);
    CHECK_EQ_INT(ptu_sdf_build(&sdf, &mesh, &t, 0.004, NULL, 0), 0);
    int threads = omp_get_max_threads();
    const pt_tissue_project_work work = {projected, reaction};
    for (int variant = 0; variant < 4; variant++) {
        const pt_convex *cv = variant == 0 ? &e : variant == 1 ? &bx : NULL;
        pt_vec3 c = {0.001, (cv == &bx ? 0.02 : 0.05) - 0.008, 0.002}; /* 8 mm into the slab */
        pt_tissue_body b = {cv, &mesh, &t, variant == 3 ? &sdf : NULL, c, ptu_q_axis_angle(ptu_v3(1, 0.2, 0), 0.3),
                            {c, {0, -0.01, 0.003}, {0.5, 0, 0.2}}};
        pt_tissue_contact_params p = {0.3};
        memcpy(ya, y0, sizeof y0);
        memcpy(yb, y0, sizeof y0);
        pt_wrench wa = {{0, 0, 0}, {0, 0, 0}}, wb = wa, wc = wa, wd = wa;
        int na = ptu_tissue_project(&p, &b, SN, ya, yprev, m, fix, 1e-3, &wa);
        omp_set_num_threads(2);
        int nb = ptu_tissue_project_nodes(&p, &b, &(pt_tissue_nodes){SN, NULL, yb, yprev, m, fix}, 1e-3, &work, &wb);
        CHECK_MSG(na > 100, "variant %d projected only %d nodes", variant, na);
        CHECK_EQ_INT(nb, na);
        CHECK_MSG(memcmp(ya, yb, sizeof ya) == 0, "variant %d: node positions differ", variant);
        CHECK_MSG(memcmp(&wa, &wb, sizeof wa) == 0, "variant %d: wrench %.17g against %.17g", variant, wa.force.y,
                  wb.force.y);
        int flagged = 0, flags_right = 1;
        for (int i = 0; i < SN; i++) {
            flagged += projected[i];
            int moved = memcmp(ya + 3 * i, y0 + 3 * i, 3 * sizeof(double)) != 0;
            flags_right &= projected[i] == moved;
        }
        CHECK_EQ_INT(flagged, na);
        CHECK_MSG(flags_right, "variant %d: the flags are not the nodes that moved", variant);

        for (int i = 0; i < 3 * SN; i++) ua[i] = ub[i] = y0[i] - ref[i];
        omp_set_num_threads(1);
        int nc = ptu_tissue_project_nodes(&p, &b, &(pt_tissue_nodes){SN, ref, ua, uprev, m, fix}, 1e-3, &work, &wc);
        memcpy(projected1, projected, sizeof projected);
        omp_set_num_threads(2);
        int nd = ptu_tissue_project_nodes(&p, &b, &(pt_tissue_nodes){SN, ref, ub, uprev, m, fix}, 1e-3, &work, &wd);
        CHECK_MSG(nc > 100 && abs(nc - na) <= na / 100, "variant %d: %d nodes from displacements, %d from positions",
                  variant, nc, na);
        CHECK_EQ_INT(nd, nc);
        CHECK_MSG(memcmp(ua, ub, sizeof ua) == 0, "variant %d: displacements differ", variant);
        CHECK_MSG(memcmp(projected1, projected, sizeof projected) == 0, "variant %d: flags differ", variant);
        CHECK_MSG(memcmp(&wc, &wd, sizeof wc) == 0, "variant %d: wrench %.17g against %.17g", variant, wc.force.y,
                  wd.force.y);
    }
    omp_set_num_threads(threads);
    ptu_sdf_free(&sdf);
    ptu_bvh_free(&t);
    ptu_trimesh_free(&mesh);
}

CHECK_MAIN("contact_tissue", CASE(sphere_pushes_nodes_to_its_surface), CASE(friction_sticks_and_slips),
           CASE(mirrored_nodes_move_to_mirrored_places), CASE(mesh_body_matches_convex), CASE(distance_field_of_sphere),
           CASE(parallel_projection_matches_serial_bit_for_bit))
