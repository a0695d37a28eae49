/* The fully dilated cervix: a ring around the inlet axis, 10 cm across inside, 1 cm wall, 3 cm
 * high, its lower edge just above the inlet, raised in 2 mm steps until it clears the bone
 * (the promontory and the pubic crest rise above the inlet plane in some pelves). */
#include "anatomy_tissue_kinds.h"

#include <math.h>
#include <stdlib.h>

#include "fail.h"
#include "partus/error.h"

#define INNER_R_M 0.05
#define WALL_M 0.01
#define HEIGHT_M 0.03
#define LIFT_STEP_M 0.002
#define LIFT_MAX_M 0.04

typedef struct { double y0; } ring;

static pt_vec3 ring_map(double u, double v, double w, void *user)
{
    const ring *r = user;
    double a = 2 * PT_PI * u, rad = INNER_R_M + WALL_M * w;
    return ptu_v3(rad * sin(a), r->y0 + HEIGHT_M * v, rad * cos(a));
}

/* The lowest start at which the ring's outer and inner walls keep clear of every bone. */
static int clear_height(const anat_bones *b, double *y0)
{
    for (double lift = LIFT_STEP_M; lift <= LIFT_MAX_M + 1e-12; lift += LIFT_STEP_M) {
        int ok = 1;
        for (int i = 0; i < 96 && ok; i++)
            for (int j = 0; j <= 6 && ok; j++)
                for (int k = 0; k <= 2 && ok; k++) {
                    ring r = {lift};
                    pt_vec3 p = ring_map(i / 96.0, j / 6.0, k / 2.0, &r);
                    ok = anat_bone_distance(b, p, 0.006, NULL, NULL) > 0.005;
                }
        if (ok) {
            *y0 = lift;
            return 0;
        }
    }
    return -1;
}

int anat_cervix(const pt_pelvis *pv, const anat_bones *b, int full, pt_tetmesh *mesh, int **cand, int *ncand,
                char *err, size_t errsz)
{
    (void)pv;
    ring r;
    if (clear_height(b, &r.y0) < 0)
        return ptu_fail(err, errsz, PT_ERANGE, "cervix: no height up to %.0f cm above the inlet clears the bone",
                        100 * LIFT_MAX_M);
    int nu = full ? 96 : 48, nv = full ? 8 : 4, nw = full ? 3 : 2;
    int rc = anat_mapped_grid(mesh, nu, nv, nw, PTT_SPLIT5, 1, ring_map, &r, err, errsz);
    if (rc) return rc;
    *cand = malloc(sizeof(int) * (size_t)(nu * (nw + 1)));
    if (!*cand) {
        pt_tetmesh_free(mesh);
        return ptu_fail(err, errsz, PT_ENOMEM, "cervix: out of memory");
    }
    int n = 0;
    for (int k = 0; k <= nw; k++)
        for (int i = 0; i < nu; i++) (*cand)[n++] = anat_grid_node(nu, nv, 1, i, nv, k);
    *ncand = n;
    return 0;
}
