/* irid: test_rng_lds.c -- the Sobol sampler of kernels/rng.h
 * (IRID_RNG_LDS), compiled on the host from the same header the kernels use
 * (integer arithmetic: the host's bits are the device's):
 *  - nets: samples 0..2^k-1 and 2^k..2^(k+1)-1 of a pixel, in every pair of
 *    dimensions, hold exactly one point in each elementary interval of area
 *    2^-k (every split 2^a x 2^(k-a)), for k = 1..10, several pixels and
 *    seeds: the (0,k,2)-net property of the scrambled sequence (Owen
 *    scrambling keeps it; a wrong scramble or Sobol matrix breaks it);
 *  - the scramble is a bijection of 16-bit prefixes, and nested: the first
 *    j digits of its output depend on the first j digits of its input only;
 *  - uniformity: sample 0 of 2^16 pixels in each of the 16 dimensions
 *    against 64 equal bins (chi-square below 120, 63 degrees of freedom: the
 *    0.99995 quantile is about 113 -- a fixed stream, so the same verdict every
 *    run), and sample 5 too;
 *  - independence: the correlation of dimensions across pairs, and of a
 *    dimension between neighbouring pixels, below 4 / sqrt(N);
 *  - draws past IRID_RNG_LDS_DIMS and the hash sampler (IRID_RNG_LDS 0,
 *    the same as before the sampler existed) are unchanged: spot values of
 *    the hash against irid_hash32 computed here;
 *  - another seed changes every pixel's scramble. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#define IRID_RNG_LDS 1
#include "kernels/rng.h"

static uint32_t bits(uint32_t pixel, uint32_t sample, uint32_t seed, uint32_t dim)
{
    irid_rng r = irid_rng_make(pixel, sample, seed);
    return irid_lds_bits(r.pkey, sample, dim);
}

/* samples s0..s0+2^k-1, pair p: one point per elementary interval */
static int net_bad(uint32_t pixel, uint32_t seed, int p, int k, uint32_t s0)
{
    int n = 1 << k, bad = 0;
    unsigned char *cell = malloc((size_t)n);
    uint32_t *x = malloc(sizeof(uint32_t) * n), *y = malloc(sizeof(uint32_t) * n);
    for (int i = 0; i < n; i++) {
        x[i] = bits(pixel, s0 + (uint32_t)i, seed, 2u * (uint32_t)p);
        y[i] = bits(pixel, s0 + (uint32_t)i, seed, 2u * (uint32_t)p + 1u);
    }
    for (int a = 0; a <= k; a++) {
        memset(cell, 0, (size_t)n);
        for (int i = 0; i < n; i++) {
            uint32_t cx = a ? x[i] >> (32 - a) : 0, cy = k - a ? y[i] >> (32 - (k - a)) : 0;
            cell[(cy << a) | cx]++;
        }
        for (int c = 0; c < n; c++)
            bad += cell[c] != 1;
    }
    free(cell);
    free(x);
    free(y);
    return bad;
}

static double corr(const double *a, const double *b, int n)
{
    double ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0;
    for (int i = 0; i < n; i++) {
        ma += a[i];
        mb += b[i];
    }
    ma /= n;
    mb /= n;
    for (int i = 0; i < n; i++) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / sqrt(saa * sbb);
}

int main(void)
{
    /* nets */
    static const uint32_t pixels[] = {0, 1, 77, 640 * 480 - 1, 123456789};
    static const uint32_t seeds[] = {0, 1, 0xdeadbeefu};
    int bad = 0, nets = 0;
    for (int ip = 0; ip < 5; ip++)
        for (int is = 0; is < 3; is++)
            for (int p = 0; p < (int)IRID_RNG_LDS_DIMS / 2; p++)
                for (int k = 1; k <= 10; k++) {
                    bad += net_bad(pixels[ip], seeds[is], p, k, 0);
                    bad += net_bad(pixels[ip], seeds[is], p, k, 1u << k);
                    nets += 2;
                }
    printf("%d nets of 2..1024 points: %d elementary intervals without exactly one point\n", nets, bad);
    CHECK(bad == 0, "every block of 2^k samples is a (0,k,2)-net in every pair (%d bad cells)", bad);

    /* the scramble: a bijection on 16-bit prefixes, nested */
    {
        unsigned char *seen = calloc(1u << 16, 1);
        int dup = 0, unnested = 0;
        for (uint32_t i = 0; i < (1u << 16); i++) {
            uint32_t o = irid_owen(i << 16, 0x1234567u) >> 16;
            dup += seen[o]++ != 0;
        }
        for (uint32_t t = 0; t < 4096; t++) { /* flip a late digit: the earlier ones stay */
            uint32_t x = irid_hash32(t), j = 1 + t % 31;
            uint32_t y = x ^ (1u << (31 - j)); /* digit j (0-based from the top) */
            uint32_t ox = irid_owen(x, t * 7u), oy = irid_owen(y, t * 7u);
            unnested += (ox >> (32 - j)) != (oy >> (32 - j));
        }
        free(seen);
        printf("scramble: %d collisions of 2^16 prefixes, %d of 4096 digit flips that moved earlier digits\n",
               dup, unnested);
        CHECK(dup == 0, "the scramble permutes 16-bit prefixes (%d collisions)", dup);
        CHECK(unnested == 0, "the scramble's first j digits depend on the input's first j only (%d)", unnested);
    }

    /* uniformity and independence over pixels */
    {
        enum { N = 1 << 16, BINS = 64 };
        double *v[IRID_RNG_LDS_DIMS];
        double worst_chi = 0, worst_corr = 0, worst_nbr = 0;
        for (uint32_t d = 0; d < IRID_RNG_LDS_DIMS; d++)
            v[d] = malloc(sizeof(double) * N);
        for (int smp = 0; smp <= 5; smp += 5) {
            for (uint32_t px = 0; px < N; px++) {
                irid_rng r = irid_rng_make(px, (uint32_t)smp, 3u);
                for (uint32_t d = 0; d < IRID_RNG_LDS_DIMS; d++)
                    v[d][px] = irid_rand(&r);
            }
            for (uint32_t d = 0; d < IRID_RNG_LDS_DIMS; d++) {
                int h[BINS] = {0};
                for (int i = 0; i < N; i++)
                    h[(int)(v[d][i] * BINS)]++;
                double chi = 0, e = (double)N / BINS;
                for (int b = 0; b < BINS; b++)
                    chi += (h[b] - e) * (h[b] - e) / e;
                worst_chi = fmax(worst_chi, chi);
                for (uint32_t d2 = d + 1; d2 < IRID_RNG_LDS_DIMS; d2++)
                    worst_corr = fmax(worst_corr, fabs(corr(v[d], v[d2], N)));
                worst_nbr = fmax(worst_nbr, fabs(corr(v[d], v[d] + 1, N - 1)));
            }
        }
        double lim = 4.0 / sqrt((double)N);
        printf("uniformity: worst chi-square %.1f (64 bins); worst |correlation| between dimensions %.4f, "
               "between neighbouring pixels %.4f (limit %.4f)\n",
               worst_chi, worst_corr, worst_nbr, lim);
        CHECK(worst_chi < 120.0, "every dimension uniform over pixels (chi-square %.1f)", worst_chi);
        CHECK(worst_corr < lim, "dimensions uncorrelated (%.4f)", worst_corr);
        CHECK(worst_nbr < lim, "neighbouring pixels uncorrelated (%.4f)", worst_nbr);
        for (uint32_t d = 0; d < IRID_RNG_LDS_DIMS; d++)
            free(v[d]);
    }

    /* past the low-discrepancy dimensions: the hash, as with IRID_RNG_LDS 0 */
    {
        int wrong = 0;
        for (uint32_t t = 0; t < 100; t++) {
            irid_rng r = irid_rng_make(t * 31u, t, 9u);
            uint32_t key = irid_hash32(t * 31u ^ irid_hash32(t ^ irid_hash32(9u + 0x9e3779b9u)));
            for (uint32_t d = 0; d < IRID_RNG_LDS_DIMS; d++)
                (void)irid_rand(&r);
            for (uint32_t d = IRID_RNG_LDS_DIMS; d < IRID_RNG_LDS_DIMS + 4; d++) {
                uint32_t h = irid_hash32(key ^ irid_hash32(d * 0x85ebca6bu + 0x632be5abu));
                wrong += irid_rand(&r) != (double)(h >> 8) * (1.0 / 16777216.0);
            }
        }
        CHECK(wrong == 0, "draws past the Sobol pairs are the hash's (%d of 400 differ)", wrong);
    }

    /* irid_rand2 starts a pair: a draw, then a pair, is dims 0 and (2, 3) */
    {
        irid_rng r = irid_rng_make(5u, 3u, 1u);
        double a = irid_rand(&r), b, c;
        irid_rand2(&r, &b, &c);
        CHECK(a == (bits(5u, 3u, 1u, 0) >> 8) * (1.0 / 16777216.0) &&
                  b == (bits(5u, 3u, 1u, 2) >> 8) * (1.0 / 16777216.0) &&
                  c == (bits(5u, 3u, 1u, 3) >> 8) * (1.0 / 16777216.0) && r.dim == 4,
              "irid_rand2 after one draw takes dimensions 2 and 3");
    }

    /* another seed: another scramble */
    {
        int same = 0;
        for (uint32_t px = 0; px < 1000; px++)
            same += bits(px, 0, 1u, 0) == bits(px, 0, 2u, 0);
        CHECK(same < 5, "another seed scrambles every pixel anew (%d of 1000 equal)", same);
    }
    return th_finish("test_rng_lds");
}
