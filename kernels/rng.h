/* irid: rng.h -- counter-based random numbers: every value is a hash of
 * (pixel, sample, dimension, seed), so any tile, crop or sample range of an
 * image reproduces the full render exactly, on any device.
 * The mixer is the 32-bit "lowbias32" integer hash (Chris Wellons, 2018),
 * applied to a combination of the counters.  Optionally (IRID_RNG_LDS) the
 * first draws are scrambled low-discrepancy points instead (below). */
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

/* ------------------------------------------------ low-discrepancy samples
 * With IRID_RNG_LDS 1 (a build option, render.sampler "sobol") the first
 * IRID_RNG_LDS_DIMS draws of a stream come from a scrambled Sobol (0,2)-
 * sequence instead of the hash: consecutive draws pair up (dims 2p and
 * 2p+1; irid_rand2 starts a new pair), each pair is the sequence's first two
 * dimensions at the pixel's own shuffled sample index, and both coordinates
 * are nested-uniform (Owen) scrambled per pixel and pair.  This is the
 * "shuffled, scrambled Sobol pairs" construction of Burley, Practical
 * Hash-based Owen Scrambling, JCGT 9(4), 2020, with the hash-based Owen
 * scramble of Laine and Karras (2011); the scramble below is irid's own
 * (docs/renderer.md, "Samples").  Properties the tests check
 * (tests/test_rng_lds.c): samples 0..2^k-1 of a pixel are a (0,k,2)-net in
 * every pair (one point in each elementary interval of area 2^-k), every
 * draw is uniform, and a value depends only on (pixel, sample, dimension,
 * seed), as the hash draws do.  Draws past IRID_RNG_LDS_DIMS use the hash. */
#ifndef IRID_RNG_LDS
#define IRID_RNG_LDS 0
#endif
#define IRID_RNG_LDS_DIMS 16u

/* the bits of x in reverse order (OpenCL C 1.2 has no builtin) */
IRID_FN uint irid_bit_reverse(uint x)
{
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

/* A nested uniform scramble of a 32-bit fraction x (bit 31 is the first
 * binary digit): a permutation in which each digit is flipped by a function
 * of the seed and of the digits before it only.  In the bit-reversed word
 * the digits run from bit 0 up, and each step below changes bit k by a
 * function of bits below k alone (x ^= x * even, x += c, x *= odd), which
 * is that property. */
IRID_FN uint irid_owen(uint x, uint seed)
{
    x = irid_bit_reverse(x);
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x += irid_hash32(seed);
    x ^= x * 0x53a22864u;
    return irid_bit_reverse(x);
}

/* The Sobol sequence's second dimension at index i (the first is
 * irid_bit_reverse(i)): the XOR of the columns of the Pascal matrix mod 2,
 * v_0 = 2^31, v_k = v_(k-1) ^ (v_(k-1) >> 1), for the set bits of i. */
IRID_FN uint irid_sobol1(uint i)
{
    uint r = 0u, v = 0x80000000u;
    for (; i != 0u; i >>= 1) {
        if (i & 1u)
            r ^= v;
        v ^= v >> 1;
    }
    return r;
}

/* Draw `dim` (< IRID_RNG_LDS_DIMS) of sample `sample` of the pixel whose
 * key is pkey, as 32 bits. */
IRID_FN uint irid_lds_bits(uint pkey, uint sample, uint dim)
{
    uint pair_seed = irid_hash32(pkey ^ irid_hash32((dim >> 1) * 0x68e31da4u + 0x1b56c4e9u));
    uint idx = irid_owen(sample, pair_seed); /* the pixel's own order of the sequence */
    uint v = (dim & 1u) ? irid_sobol1(idx) : irid_bit_reverse(idx);
    return irid_owen(v, irid_hash32(pair_seed + 0x9e3779b9u * (1u + (dim & 1u))));
}

/* A stream for one (pixel, sample) under a seed; draws advance `dim`. */
typedef struct irid_rng {
    uint key;    /* of (pixel, sample, seed): the hash draws */
    uint dim;
    uint pkey;   /* of (pixel, seed): the scrambles of the low-discrepancy draws */
    uint sample;
} irid_rng;

IRID_FN irid_rng irid_rng_make(uint pixel, uint sample, uint seed)
{
    irid_rng r;
    r.key = irid_hash32(pixel ^ irid_hash32(sample ^ irid_hash32(seed + 0x9e3779b9u)));
    r.dim = 0;
    r.pkey = irid_hash32(pixel * 0x2c1b3c6du ^ irid_hash32(seed + 0x7f4a7c15u));
    r.sample = sample;
    return r;
}

/* Uniform in [0, 1): 24 random bits. */
IRID_FN real irid_rand(irid_rng *r)
{
    uint d = r->dim++;
    uint h;
#if IRID_RNG_LDS
    if (d < IRID_RNG_LDS_DIMS)
        h = irid_lds_bits(r->pkey, r->sample, d);
    else
#endif
        h = irid_hash32(r->key ^ irid_hash32(d * 0x85ebca6bu + 0x632be5abu));
    return (real)(h >> 8) * (real)(1.0 / 16777216.0);
}

/* Two draws for one 2-D decision (a point in a pixel, on a light, a lobe
 * direction): with low-discrepancy draws they are one pair of the sequence
 * (the stream moves to the next pair's start first); with hash draws, two
 * consecutive draws. */
IRID_FN void irid_rand2(irid_rng *r, real *a, real *b)
{
#if IRID_RNG_LDS
    r->dim = (r->dim + 1u) & ~1u;
#endif
    *a = irid_rand(r);
    *b = irid_rand(r);
}

#endif
