#include "config.h"
/* build_rng.c — the builders' random numbers, independent of libc so that
 * an aggregate is the same on every machine for the same seed.
 * xoshiro256** 1.0 (Blackman & Vigna 2018, "Scrambled linear pseudorandom
 * number generators"), seeded by splitmix64 (Steele, Lea & Flood 2014). */
#include <math.h>

#include "sand.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void sand_rng_seed(sand_rng *g, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++)
        g->s[i] = splitmix64(&x);   /* never all zero (splitmix64 is a bijection) */
}

static inline uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

uint64_t sand_rng_next(sand_rng *g)
{
    uint64_t *s = g->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double sand_rng_uniform(sand_rng *g)
{
    /* the top 53 bits as a multiple of 2^-53 (Vigna's recommendation) */
    return (double)(sand_rng_next(g) >> 11) * 0x1.0p-53;
}

void sand_rng_direction(sand_rng *g, double u[3])
{
    /* Archimedes: z uniform in [-1, 1], azimuth uniform -> uniform on S^2 */
    double z = 2.0 * sand_rng_uniform(g) - 1.0;
    double phi = 2.0 * M_PI * sand_rng_uniform(g);
    double s = sqrt(fmax(0.0, 1.0 - z * z));
    u[0] = s * cos(phi);
    u[1] = s * sin(phi);
    u[2] = z;
}
