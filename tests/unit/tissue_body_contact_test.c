/* The per-body tissue contact (pt_tissue_body_contact_get): a 1 kg sphere at rest on a block of
 * soft tissue (assets/scenarios/tissue-demo.json) is held by a force equal to its weight, acting
 * at the top of the block under the sphere; the per-body forces add up to the tissue's status;
 * indices out of range are refused. */
#include "check.h"
#include "partus/partus.h"
#include "partus/tissue.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static pt_model *load(void)
{
    char path[600], err[2048] = "";
    const char *root = getenv("PARTUS_ROOT");
    snprintf(path, sizeof path, "%s/assets/scenarios/tissue-demo.json", root ? root : ".");
    pt_spec *s = pt_spec_load(path, err, sizeof err);
    CHECK_MSG(s != NULL, "%s", err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    CHECK_MSG(m != NULL, "%s", err);
    pt_spec_free(s);
    return m;
}

static void sphere_weight_on_the_tissue(void)
{
    pt_model *m = load();
    if (!m) return;
    pt_data *d = pt_data_create(m);
    CHECK_EQ_INT(pt_tissue_body_count(m, 0), 1);
    for (int i = 0; i < 2500; i++) pt_step(m, d); /* at rest under its weight, before the load */
    pt_tissue_body_contact c;
    CHECK_EQ_INT(pt_tissue_body_contact_get(m, d, 0, 0, &c), PT_OK);
    int head = 0;
    CHECK_EQ_INT(c.body, head);
    const double weight = m->body_mass[head] * 9.81;
    CHECK_REL(c.force[1], weight, 0.02);
    CHECK(fabs(c.force[0]) < 1e-3 * weight && fabs(c.force[2]) < 1e-3 * weight);
    CHECK(c.mass > 0);
    CHECK_NEAR(c.centroid[0], d->body_pos[0], 2e-3);
    CHECK_NEAR(c.centroid[2], d->body_pos[2], 2e-3);
    CHECK(c.centroid[1] < 0.04 && c.centroid[1] > 0.035); /* the block's top is at 0.04 m */
    pt_tissue_status st;
    CHECK_EQ_INT(pt_tissue_status_get(m, d, 0, &st), PT_OK);
    for (int k = 0; k < 3; k++) CHECK(st.force[k] == c.force[k]);
    CHECK(st.contact_mass == c.mass);
    pt_data_free(d);
    pt_model_free(m);
}

static void out_of_range_is_refused(void)
{
    pt_model *m = load();
    if (!m) return;
    pt_data *d = pt_data_create(m);
    pt_tissue_body_contact c;
    CHECK_EQ_INT(pt_tissue_body_contact_get(m, d, 0, 1, &c), PT_ERANGE);
    CHECK_EQ_INT(pt_tissue_body_contact_get(m, d, 0, -1, &c), PT_ERANGE);
    CHECK_EQ_INT(pt_tissue_body_contact_get(m, d, 1, 0, &c), PT_ERANGE);
    CHECK_EQ_INT(pt_tissue_body_count(m, 1), 0);
    CHECK_EQ_INT(pt_tissue_body_count(m, -1), 0);
    /* before any step nothing touches */
    CHECK_EQ_INT(pt_tissue_body_contact_get(m, d, 0, 0, &c), PT_OK);
    CHECK(c.mass == 0 && c.force[1] == 0);
    pt_data_free(d);
    pt_model_free(m);
}

CHECK_MAIN("tissue_body_contact", CASE(sphere_weight_on_the_tissue), CASE(out_of_range_is_refused))
