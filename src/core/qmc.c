/* qmc.c: the sample sequence (qmc.h). For now independent hashed
 * uniform numbers per (key, index, dim); issue 9 replaces them with
 * Owen-scrambled Sobol points behind the same contract. */
#include "envmap/qmc.h"

static uint64_t mix(uint64_t z)
{
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
	return z ^ (z >> 31);
}

double em_qmc_1d(uint64_t key, uint32_t index, uint32_t dim)
{
	uint64_t z = mix(key ^ mix(((uint64_t)index << 32 | dim) + 0x9e3779b97f4a7c15u));
	return (double)(z >> 11) * 0x1p-53;
}

void em_qmc_2d(uint64_t key, uint32_t index, uint32_t dim, double out[2])
{
	out[0] = em_qmc_1d(key, index, dim);
	out[1] = em_qmc_1d(key, index, dim + 1);
}
