/* qmc.c: the sample sequence (qmc.h): Owen-scrambled Sobol points by
 * Burley's hashing (2020, "Practical Hash-based Owen Scrambling", JCGT
 * 9(4)), padded in pairs of dimensions.
 *
 * Why pairs: Sobol dimensions 0 and 1 (van der Corput and Joe-Kuo's
 * first, the Pascal matrix) form a (0,2)-sequence, so every 2^m prefix
 * of their points is a (0,m,2)-net, stratified in every 2^a x 2^(m-a)
 * grid. No pair of higher Sobol dimensions is; so every pair of
 * dimensions (2g, 2g + 1) is its own copy of dimensions 0 and 1, its
 * index shuffled and its values scrambled with seeds of (key, g). The
 * shuffle is an Owen scramble of the index: it maps each aligned block of
 * 2^m indices onto another, so prefixes stay nets, and it decorrelates
 * the pairs (padding). Callers put what they draw together in one pair. */
#include "envmap/qmc.h"

static uint64_t mix(uint64_t z)
{
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
	return z ^ (z >> 31);
}

static uint32_t reverse_bits(uint32_t x)
{
	x = (x << 16) | (x >> 16);
	x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
	x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
	x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
	return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

/* Burley's improved Laine-Karras permutation: each output bit depends
 * only on the input bits below it (adds and multiplications by even
 * constants carry upwards only), which is what makes it an Owen
 * scramble of the bit-reversed value. */
static uint32_t laine_karras(uint32_t x, uint32_t seed)
{
	x += seed;
	x ^= x * 0x6c50b47cu;
	x ^= x * 0xb82f1e52u;
	x ^= x * 0xc7afe638u;
	x ^= x * 0x8d22f6e6u;
	return x;
}

/* Nested uniform (Owen) scramble of x read as a binary fraction: digit k
 * flipped by a hash of the digits before it. */
static uint32_t owen_scramble(uint32_t x, uint32_t seed)
{
	return reverse_bits(laine_karras(reverse_bits(x), seed));
}

/* Sobol dimension 1: Joe and Kuo's first polynomial (s = 1, a = 0,
 * m1 = 1), whose direction numbers follow v(k+1) = v(k) ^ v(k) >> 1. */
static uint32_t sobol1(uint32_t index)
{
	uint32_t x = 0;
	for (uint32_t v = 1u << 31; index; index >>= 1, v ^= v >> 1)
		if (index & 1)
			x ^= v;
	return x;
}

/* Dimension dim of point index, as 32 fraction bits. */
static uint32_t point(uint64_t key, uint32_t index, uint32_t dim)
{
	uint64_t h = mix(key ^ mix((uint64_t)(dim >> 1) + 0x9e3779b97f4a7c15u));
	uint32_t i = owen_scramble(index, (uint32_t)h);
	/* dimension 0 is van der Corput: the index's bits reversed */
	uint32_t x = dim & 1 ? sobol1(i) : reverse_bits(i);
	return owen_scramble(x, (uint32_t)(mix(h + 1 + (dim & 1)) >> 32));
}

double em_qmc_1d(uint64_t key, uint32_t index, uint32_t dim)
{
	return (double)point(key, index, dim) * 0x1p-32;
}

void em_qmc_2d(uint64_t key, uint32_t index, uint32_t dim, double out[2])
{
	out[0] = em_qmc_1d(key, index, dim);
	out[1] = em_qmc_1d(key, index, dim + 1);
}
