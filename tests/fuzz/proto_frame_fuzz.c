/* libFuzzer target: the frame decoder (header, chunk assembly, inflate, block walk).
 * The input is split into messages at each u16 length prefix. */
#include "partus/proto_frame.h"

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ptp_assembler a = {0};
    size_t at = 0;
    while (at + 2 <= size) {
        size_t len = (size_t)data[at] | (size_t)data[at + 1] << 8;
        at += 2;
        if (len > size - at) len = size - at;
        if (ptp_assemble(&a, data + at, len) == 1) {
            ptp_frame_view v;
            if (ptp_parse_payload(a.raw.data, a.raw.len, &v) == 0) {
                volatile float sink = 0;
                for (size_t i = 0; i < 7 * (size_t)v.nbody; i++) sink += ptp_f32_at(v.poses, i);
                for (size_t t = 0; t < v.ntissue; t++)
                    for (size_t i = 0; i < 3 * (size_t)v.tissue[t].nnode; i++)
                        sink += ptp_i16_at(v.tissue[t].values, i);
                (void)sink;
            }
        }
        at += len;
    }
    ptp_parse_payload(data, size, &(ptp_frame_view){0});
    ptp_assembler_free(&a);
    return 0;
}
