/* State identity and persistence: a hash of the integration state, and snapshots that
 * restore it exactly. A snapshot is a flat image with a header (magic, layout hash, size,
 * checksum); restoring one that is corrupt or from another layout fails and leaves the data
 * unchanged. Restore-then-step equals uninterrupted stepping bit for bit. */
#ifndef PARTUS_STATE_H
#define PARTUS_STATE_H

#include <stddef.h>
#include <stdint.h>
#include "partus/model.h"
#include "partus/data.h"

/* 64-bit FNV-1a over every state field, in field-table order. */
uint64_t pt_state_hash(const pt_model *m, const pt_data *d);

/* Hash of the state layout of models like m: field names and sizes, and the rest geometry and
 * numbering of its tissue meshes (their displacements are indexed by node). */
uint64_t pt_layout_hash(const pt_model *m);

/* Bytes a snapshot of m takes. */
size_t pt_snapshot_size(const pt_model *m);

/* Writes a snapshot into buf. Returns the bytes written or PT_EINVAL when bufsz is short. */
long pt_snapshot(const pt_model *m, const pt_data *d, void *buf, size_t bufsz);

/* Restores a snapshot. Returns 0, PT_ECORRUPT (bad magic, size or checksum) or PT_ELAYOUT
 * (made by a model of another layout); on error d is unchanged. */
int pt_restore(const pt_model *m, pt_data *d, const void *buf, size_t len);

/* Snapshot compressed with zlib (a checkpoint). *out is malloc'ed; the caller frees it.
 * Returns the compressed size or a negative error. */
long pt_checkpoint_encode(const pt_model *m, const pt_data *d, unsigned char **out);

/* Restores a checkpoint made by pt_checkpoint_encode. Errors as pt_restore. */
int pt_checkpoint_decode(const pt_model *m, pt_data *d, const void *buf, size_t len);

#endif
