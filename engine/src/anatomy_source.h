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

/* The anatomy directory for a scenario whose data directory is data_dir (assets/data beside its
 * assets/scenarios): pt_anatomy_dir of the repository that holds it, else of the working
 * directory; NULL when neither has one. */
const char *anat_dir_for(const char *data_dir, char *buf, size_t bufsz);
/* What to do when anat_dir_for finds none, for the messages that say so. */
#define ANAT_DIR_HINT "make fetch-anatomy, or set PARTUS_ANATOMY_DIR to the Visible Human Female pelvis"

/* The pelves one compile has built, one per source: a scene names its pelvis once for each
 * bone it collides with and each tissue it grows, and each build measures and indexes the whole
 * pelvis again (about 0.2 s for a procedural one). Zero-initialised; anat_pelves_free ends it. */
typedef struct anat_pelves {
    const char *data_dir; /* the scenario's data directory (NULL: the working directory's) */
    pt_pelvis pelvis[ANAT_SOURCE_VHF + 2]; /* the sources, then the decimated VHF */
    unsigned char built[ANAT_SOURCE_VHF + 2];
} anat_pelves;

/* The pelvis of a source (decimated: the VHF's 12k-triangle parts), built on first use and
 * owned by the cache; a failed build is not kept. Returns NULL with a message in err. */
const pt_pelvis *anat_pelves_get(anat_pelves *c, int source, int decimated, char *err, size_t errsz);
void anat_pelves_free(anat_pelves *c);

#endif
