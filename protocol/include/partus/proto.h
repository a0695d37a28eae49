/* partus.v1 wire protocol: binary frames and JSON control messages (see protocol/SPEC.md). */
#ifndef PARTUS_PROTO_H
#define PARTUS_PROTO_H

#include "partus/proto_cmd.h"
#include "partus/proto_frame.h"

#endif
