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

/* Sobol dimension 1, Joe and Kuo's first polynomial (s = 1, a = 0,
 * m1 = 1), bit-reversed: its generator matrix is Pascal's triangle mod 2,
 * and C(t, r) is odd when the bits of r are a subset of t's (Lucas), so
 * output bit r is the XOR of the index bits t that contain r: a superset
 * sum over the 5 bits of the bit positions, 5 shift-mask steps instead of
 * a loop over 32 direction numbers. */
static uint32_t sobol1_reversed(uint32_t i)
{
	i ^= (i >> 1) & 0x55555555u;
	i ^= (i >> 2) & 0x33333333u;
	i ^= (i >> 4) & 0x0f0f0f0fu;
	i ^= (i >> 8) & 0x00ff00ffu;
	return i ^ (i >> 16);
}

/* Dimensions 2 group and 2 group + 1 of point index, as 32 fraction
 * bits. Owen scrambling reverses the bits to hash them and back; Sobol
 * dimension 0 (van der Corput) is the index reversed, and dimension 1
 * comes reversed, so each value is one reversal. */
static void pair(uint64_t key, uint32_t index, uint32_t group, uint32_t out[2])
{
	/* splitmix64's stream: the group's seeds from the key */
	uint64_t h = mix(key + (group + 1) * 0x9e3779b97f4a7c15u), h2 = mix(h);
	uint32_t i = owen_scramble(index, (uint32_t)h);
	out[0] = reverse_bits(laine_karras(i, (uint32_t)(h >> 32)));
	out[1] = reverse_bits(laine_karras(sobol1_reversed(i), (uint32_t)h2));
}

double em_qmc_1d(uint64_t key, uint32_t index, uint32_t dim)
{
	uint32_t x[2];
	pair(key, index, dim >> 1, x);
	return (double)x[dim & 1] * 0x1p-32;
}

void em_qmc_2d(uint64_t key, uint32_t index, uint32_t dim, double out[2])
{
	if (dim & 1) { /* across two pairs */
		out[0] = em_qmc_1d(key, index, dim);
		out[1] = em_qmc_1d(key, index, dim + 1);
		return;
	}
	uint32_t x[2];
	pair(key, index, dim >> 1, x);
	out[0] = (double)x[0] * 0x1p-32;
	out[1] = (double)x[1] * 0x1p-32;
}
