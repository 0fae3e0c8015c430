/* irid: rng.h -- counter-based random numbers: every value is a hash of
 * (pixel, sample, dimension, seed), so any tile, crop or sample range of an
 * image reproduces the full render exactly, on any device.
 * The mixer is the 32-bit "lowbias32" integer hash (Chris Wellons, 2018),
 * applied to a combination of the counters. */
#ifndef IRID_RNG_H
#define IRID_RNG_H

#include "compat.h"

IRID_FN uint irid_hash32(uint x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/* A stream for one (pixel, sample) under a seed; draws advance `dim`. */
typedef struct irid_rng {
    uint key;
    uint dim;
} irid_rng;

IRID_FN irid_rng irid_rng_make(uint pixel, uint sample, uint seed)
{
    irid_rng r;
    r.key = irid_hash32(pixel ^ irid_hash32(sample ^ irid_hash32(seed + 0x9e3779b9u)));
    r.dim = 0;
    return r;
}

/* Uniform in [0, 1): 24 random bits. */
IRID_FN real irid_rand(irid_rng *r)
{
    uint h = irid_hash32(r->key ^ irid_hash32(r->dim++ * 0x85ebca6bu + 0x632be5abu));
    return (real)(h >> 8) * (real)(1.0 / 16777216.0);
}

#endif
