/* A pelvis named as scenarios name it: one of the Caldwell-Moloy presets ("gynecoid", "android",
 * "anthropoid", "platypelloid"), built procedurally, or "vhf", the Visible Human Female pelvis
 * read from the anatomy directory (pt_anatomy_dir). */
#ifndef PARTUS_ANATOMY_SOURCE_H
#define PARTUS_ANATOMY_SOURCE_H

#include <stddef.h>

#include "partus/anatomy.h"

/* The Visible Human Female pelvis, after the preset types. */
#define ANAT_SOURCE_VHF PTT_PELVIS_NTYPE

/* The source by name: a ptt_pelvis_type, ANAT_SOURCE_VHF, or PT_ENOENT. */
int anat_source_from_name(const char *name);
/* "gynecoid|android|anthropoid|platypelloid|vhf", for messages. */
const char *anat_source_names(void);

/* Builds the pelvis of a source (decimated: the VHF's 12k-triangle parts). Returns 0 or a
 * negative PT_E code with a message in err. */
int anat_source_build(int source, int decimated, pt_pelvis *out, char *err, size_t errsz);

#endif
