/* The contacts of one published state, for the CONTACTS block (SPEC.md 6): the rigid contacts
 * and each soft tissue's contact with each fetal body, the PTP_MAX_CONTACTS strongest, strongest
 * first. Fixed size: the sim thread fills it without allocating, the network thread copies it. */
#ifndef PARTUSD_CONTACT_FRAME_H
#define PARTUSD_CONTACT_FRAME_H

#include "partus/partus.h"
#include "partus/proto_frame.h"

typedef struct {
    uint32_t n;
    ptp_contact c[PTP_MAX_CONTACTS];
} pd_contact_frame;

/* The contacts after the last step of d. Tissues beyond the streamed ones (PTP_MAX_TISSUES) and
 * tissue blocks with no node in contact at the end of the step are left out. */
void pd_contact_frame_fill(pd_contact_frame *f, const pt_model *m, const pt_data *d);

#endif
