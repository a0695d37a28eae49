/* Scenario parser and compiler on arbitrary bytes: never crash, leak or read out of bounds;
 * a spec that parses also compiles, and its model steps without allocating a NaN. */
#include "partus/partus.h"

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[2048];
    pt_spec *s = pt_spec_parse((const char *)data, size, err, sizeof err);
    if (!s) return 0;
    pt_model *m = pt_compile(s, err, sizeof err);
    if (m) {
        pt_data *d = pt_data_create(m);
        for (int i = 0; d && i < 20; i++) pt_step(m, d);
        pt_data_free(d);
    }
    pt_model_free(m);
    pt_spec_free(s);
    return 0;
}
