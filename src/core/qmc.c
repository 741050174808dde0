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

/* The helpers are in qmc.h, inline for the bake's hot path:
 * em_qmc_permute is Burley's improved Laine-Karras permutation: each
 * output bit depends only on the input bits below it (adds and
 * multiplications by even constants carry upwards only), which is what
 * makes it, between two bit reversals, a nested uniform (Owen) scramble
 * of x read as a binary fraction.
 *
 * em_qmc_sobol1 is Sobol dimension 1, Joe and Kuo's first polynomial
 * (s = 1, a = 0, m1 = 1), bit-reversed: its generator matrix is Pascal's
 * triangle mod 2, and C(t, r) is odd when the bits of r are a subset of
 * t's (Lucas), so output bit r is the XOR of the index bits t that
 * contain r: a superset sum over the 5 bits of the bit positions, 5
 * shift-mask steps instead of a loop over 32 direction numbers.
 *
 * em_qmc_bits: Owen scrambling reverses the bits to hash them and back;
 * Sobol dimension 0 (van der Corput) is the index reversed, and
 * dimension 1 comes reversed, so each value is one reversal, and the
 * index's own reversal (the index's scramble) is the point's, shared by
 * all its pairs. */

double em_qmc_1d(uint64_t key, uint32_t index, uint32_t dim)
{
	uint32_t x[2];
	struct em_qmc_point pt = em_qmc_prepare(key, index);
	em_qmc_bits(&pt, dim >> 1, x);
	return (double)x[dim & 1] * 0x1p-32;
}

void em_qmc_2d(uint64_t key, uint32_t index, uint32_t dim, double out[2])
{
	if (dim & 1) { /* across two pairs */
		out[0] = em_qmc_1d(key, index, dim);
		out[1] = em_qmc_1d(key, index, dim + 1);
		return;
	}
	struct em_qmc_point pt = em_qmc_prepare(key, index);
	em_qmc_pair(&pt, dim, out);
}
