/* Tissue displacements as int16 multiples of a fixed quantum, and deltas between them. */
#include "partus/proto_frame.h"

#include <math.h>

size_t ptp_quantize(const double *disp, size_t n3, double quantum, int16_t *out)
{
    size_t clamped = 0;
    for (size_t i = 0; i < n3; i++) {
        double q = disp[i] / quantum;
        if (!(q >= -32767.0)) { out[i] = -32767; clamped++; }  /* also catches NaN */
        else if (q > 32767.0) { out[i] = 32767; clamped++; }
        else out[i] = (int16_t)lrint(q);
    }
    return clamped;
}

int ptp_delta(const int16_t *cur, const int16_t *key, size_t n3, int16_t *out)
{
    for (size_t i = 0; i < n3; i++) {
        int d = (int)cur[i] - (int)key[i];
        if (d < -32767 || d > 32767) return PTP_ERANGE;
        out[i] = (int16_t)d;
    }
    return 0;
}
