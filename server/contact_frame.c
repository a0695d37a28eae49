/* Rigid and tissue contacts to the capped, strongest-first list of a frame (contact_frame.h). */
#include "contact_frame.h"
#include "tissue_frame.h"

#include <math.h>

/* Inserts c into f, kept sorted by decreasing force; the weakest falls off a full list. */
static void keep_strongest(pd_contact_frame *f, const ptp_contact *c)
{
    uint32_t at = f->n;
    while (at > 0 && f->c[at - 1].force < c->force) at--;
    if (at >= PTP_MAX_CONTACTS) return;
    uint32_t last = f->n < PTP_MAX_CONTACTS ? f->n : PTP_MAX_CONTACTS - 1;
    for (uint32_t k = last; k > at; k--) f->c[k] = f->c[k - 1];
    f->c[at] = *c;
    if (f->n < PTP_MAX_CONTACTS) f->n++;
}

static void add_rigid(pd_contact_frame *f, const pt_model *m, const pt_data *d)
{
    int n = pt_contact_count(m, d);
    for (int i = 0; i < n; i++) {
        pt_contact pc;
        if (pt_contact_get(m, d, i, &pc) != PT_OK) continue;
        ptp_contact c = {.body_a = (uint16_t)pc.body_a, .body_b = (uint16_t)pc.body_b};
        double fn = 0;
        for (int k = 0; k < 3; k++) {
            c.point[k] = (float)pc.pos[k];
            c.normal[k] = (float)pc.normal[k];
            fn += pc.force[k] * pc.normal[k];
        }
        c.force = (float)fn;
        keep_strongest(f, &c);
    }
}

/* A tissue's push on a body acts at the centroid of its nodes in contact, along its own
 * direction: the tissue has no single surface normal there. */
static void add_tissue(pd_contact_frame *f, const pt_model *m, const pt_data *d)
{
    int nt = pd_tissue_streamed(m);
    for (int i = 0; i < nt; i++)
        for (int j = 0; j < pt_tissue_body_count(m, i); j++) {
            pt_tissue_body_contact tc;
            if (pt_tissue_body_contact_get(m, d, i, j, &tc) != PT_OK || !(tc.mass > 0)) continue;
            double mag = sqrt(tc.force[0] * tc.force[0] + tc.force[1] * tc.force[1] + tc.force[2] * tc.force[2]);
            if (!(mag > 0)) continue;
            ptp_contact c = {.body_a = (uint16_t)tc.body, .body_b = (uint16_t)(PTP_CONTACT_TISSUE | (unsigned)i),
                             .force = (float)mag};
            for (int k = 0; k < 3; k++) {
                c.point[k] = (float)tc.centroid[k];
                c.normal[k] = (float)(tc.force[k] / mag);
            }
            keep_strongest(f, &c);
        }
}

void pd_contact_frame_fill(pd_contact_frame *f, const pt_model *m, const pt_data *d)
{
    f->n = 0;
    add_rigid(f, m, d);
    add_tissue(f, m, d);
}
