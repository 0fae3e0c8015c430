/* irid: tests/ref/rng.h -- the small deterministic generators of the tests
 * and the stability benchmark (header only).  Each draws a double in [0, 1)
 * from a 64-bit state the caller owns and seeds, so that every test keeps
 * its own reproducible sequence. */
#ifndef IRID_TESTREF_RNG_H
#define IRID_TESTREF_RNG_H

#include <stdint.h>

/* xorshift64* (Vigna 2016); the state must not be 0. */
static inline double ref_xorshift_unit(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

/* splitmix64 (Steele, Lea & Flood 2014); any state. */
static inline double ref_splitmix_unit(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

#endif /* IRID_TESTREF_RNG_H */
