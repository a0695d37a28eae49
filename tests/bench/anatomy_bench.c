/* Cost of building the anatomy (once per model compile, never in a step): the fetal head and
 * trunk, the procedural pelvis for each Caldwell-Moloy preset, and the Visible Human Female pelvis
 * at both resolutions when the anatomy directory is present; the procedural pelvis is also given
 * as a ratio to the head, measured side by side. Then the whole compile of the default labour
 * scene, which names its pelvis for four bones and the levator, as a ratio to one build of that
 * pelvis: the pelvis is built once per compile, so the ratio stays near 2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "partus/anatomy.h"
#include "partus/model.h"
#include "partus/spec.h"
#include "trimesh.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(void)
{
    char err[256];
    pt_head_params hp;
    pt_head_params_default(&hp);
    pt_trimesh m;
    double t0 = now_s();
    for (int i = 0; i < 20; i++) {
        if (pt_anatomy_head(&hp, &m, NULL, err, sizeof err)) return fprintf(stderr, "anatomy_bench: %s\n", err), 1;
        ptu_trimesh_free(&m);
    }
    double head = (now_s() - t0) / 20;
    pt_trunk_params tp;
    pt_trunk_params_default(&tp);
    t0 = now_s();
    for (int i = 0; i < 20; i++) {
        if (pt_anatomy_trunk(&tp, &m, NULL, err, sizeof err)) return fprintf(stderr, "anatomy_bench: %s\n", err), 1;
        ptu_trimesh_free(&m);
    }
    double trunk = (now_s() - t0) / 20;
    printf("anatomy.head_build_ms %.3f\n", 1000 * head);
    printf("anatomy.trunk_build_ms %.3f\n", 1000 * trunk);
    double gyn = 0;
    for (int ty = 0; ty < PTT_PELVIS_NTYPE; ty++) {
        pt_pelvimetry q;
        pt_pelvimetry_preset(ty, &q);
        pt_pelvis p;
        t0 = now_s();
        if (pt_anatomy_pelvis_procedural(&q, &p, err, sizeof err)) return fprintf(stderr, "anatomy_bench: %s\n", err), 1;
        double dt = now_s() - t0;
        if (ty == PTT_GYNECOID) gyn = dt;
        int ntri = 0;
        for (int b = 0; b < PTT_PELVIS_NBONE; b++) ntri += p.bone[b]->ntri;
        printf("anatomy.pelvis_%s_build_ms %.1f\n", pt_pelvis_type_name(ty), 1000 * dt);
        printf("anatomy.pelvis_%s_triangles %d\n", pt_pelvis_type_name(ty), ntri);
        pt_anatomy_pelvis_free(&p);
    }
    printf("anatomy.pelvis_gynecoid_over_head %.1f\n", gyn / head);
    /* The compile and the one pelvis alternated, the fastest of three each. */
    const char *root = getenv("PARTUS_ROOT");
    char path[1024];
    snprintf(path, sizeof path, "%s/assets/scenarios/labour-lot.json", root ? root : ".");
    pt_spec *spec = pt_spec_load(path, err, sizeof err);
    if (!spec) return fprintf(stderr, "anatomy_bench: %s\n", err), 1;
    double compile = INFINITY, pelvis = INFINITY;
    for (int i = 0; i < 3; i++) {
        t0 = now_s();
        pt_model *model = pt_compile(spec, err, sizeof err);
        if (!model) return fprintf(stderr, "anatomy_bench: %s\n", err), 1;
        compile = fmin(compile, now_s() - t0);
        pt_model_free(model);
        pt_pelvimetry q;
        pt_pelvimetry_preset(PTT_GYNECOID, &q);
        pt_pelvis p;
        t0 = now_s();
        if (pt_anatomy_pelvis_procedural(&q, &p, err, sizeof err)) return fprintf(stderr, "anatomy_bench: %s\n", err), 1;
        pelvis = fmin(pelvis, now_s() - t0);
        pt_anatomy_pelvis_free(&p);
    }
    pt_spec_free(spec);
    printf("anatomy.labour_compile_ms %.1f\n", 1000 * compile);
    printf("anatomy.labour_compile_over_pelvis %.2f\n", compile / pelvis);
    char buf[1024];
    const char *dir = pt_anatomy_dir(getenv("PARTUS_ROOT"), buf, sizeof buf);
    for (int dec = 0; dir && dec < 2; dec++) {
        pt_pelvis p;
        t0 = now_s();
        if (pt_anatomy_pelvis_vhf(dir, dec, &p, err, sizeof err)) {
            fprintf(stderr, "anatomy_bench: %s (VHF skipped)\n", err);
            break;
        }
        printf("anatomy.pelvis_vhf%s_load_ms %.1f\n", dec ? "_12k" : "", 1000 * (now_s() - t0));
        pt_anatomy_pelvis_free(&p);
    }
    return 0;
}
