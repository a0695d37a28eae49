/* libpartus: the simulation engine. One include for the whole public API.
 *
 * Flow: scenario JSON -> pt_spec (validated) -> pt_model (immutable) -> pt_data (state),
 * then pt_step(model, data) repeatedly. Ownership: every pt_*_create/load/compile result is
 * owned by the caller and released with the matching pt_*_free. */
#ifndef PARTUS_PARTUS_H
#define PARTUS_PARTUS_H

#include "partus/math.h"
#include "partus/error.h"
#include "partus/spec.h"
#include "partus/model.h"
#include "partus/data.h"
#include "partus/step.h"
#include "partus/param.h"
#include "partus/state.h"
#include "partus/metrics.h"
#include "partus/labour.h"
#include "partus/contact.h"
#include "partus/tissue.h"

/* Library version, "major.minor.patch". */
const char *pt_version(void);

#endif
