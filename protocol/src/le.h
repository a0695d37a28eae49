/* Little-endian loads and stores that work at any alignment. */
#ifndef PARTUS_PROTO_LE_H
#define PARTUS_PROTO_LE_H

#include <stdint.h>
#include <string.h>

static inline void le_put16(uint8_t *p, uint16_t v) { p[0] = (uint8_t)v; p[1] = (uint8_t)(v >> 8); }
static inline void le_put32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (uint8_t)(v >> (8 * i));
}
static inline void le_put64(uint8_t *p, uint64_t v)
{
    for (int i = 0; i < 8; i++) p[i] = (uint8_t)(v >> (8 * i));
}
static inline uint16_t le_get16(const uint8_t *p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static inline uint32_t le_get32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}
static inline uint64_t le_get64(const uint8_t *p)
{
    return (uint64_t)le_get32(p) | (uint64_t)le_get32(p + 4) << 32;
}
static inline void le_putf32(uint8_t *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    le_put32(p, u);
}
static inline float le_getf32(const uint8_t *p)
{
    uint32_t u = le_get32(p);
    float f;
    memcpy(&f, &u, 4);
    return f;
}
static inline void le_putf64(uint8_t *p, double d)
{
    uint64_t u;
    memcpy(&u, &d, 8);
    le_put64(p, u);
}
static inline double le_getf64(const uint8_t *p)
{
    uint64_t u = le_get64(p);
    double d;
    memcpy(&d, &u, 8);
    return d;
}

#endif
