/* qmc.h: the sample sequence every Monte Carlo estimate in envmap draws
 * from: point `index` of a per-key (per texel, per pixel) sequence, any
 * dimension, in [0, 1). A pure function of (key, index, dim): the same
 * bits on any thread, in any order and in any shard of the index range.
 *
 * The points are Owen-scrambled Sobol (qmc.c), 2^32 of them per key, in
 * pairs of dimensions: for every even d, dimensions d and d + 1 of the
 * first 2^m points (or of any aligned block of 2^m indices) are a
 * (0,m,2)-net, one point in each cell of every 2^a x 2^(m-a) grid; the
 * pairs are independent of one another and every key gives another,
 * independent scrambling. So draw a 2D sample (a footprint position, a
 * direction) as an even dim and dim + 1, and give each sample a
 * dimension of its own. */
#ifndef ENVMAP_QMC_H
#define ENVMAP_QMC_H

#include <stdint.h>

/* Dimension `dim` of point `index` of the sequence keyed by key. */
double em_qmc_1d(uint64_t key, uint32_t index, uint32_t dim);
/* Dimensions dim and dim + 1 of the same point, as a 2D sample
 * (stratified together when dim is even). */
void em_qmc_2d(uint64_t key, uint32_t index, uint32_t dim, double out[2]);

/* One point (key, index) prepared for drawing many of its pairs: what
 * depends only on the point is done once (a path draws 3 pairs a
 * bounce). em_qmc_pair(pt, dim) is em_qmc_2d(key, index, dim) for even
 * dim, the same bits; inline here because it is the bake's hot path. */
struct em_qmc_point {
	uint64_t key;
	uint32_t rindex; /* the index bit-reversed */
};

/* The internals of the sequence (qmc.c tells why), shared with qmc.c. */
static inline uint64_t em_qmc_mix(uint64_t z)
{
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
	return z ^ (z >> 31);
}

static inline uint32_t em_qmc_reverse(uint32_t x)
{
	x = (x << 16) | (x >> 16);
	x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
	x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
	x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
	return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

static inline uint32_t em_qmc_permute(uint32_t x, uint32_t seed)
{
	x += seed;
	x ^= x * 0x6c50b47cu;
	x ^= x * 0xb82f1e52u;
	x ^= x * 0xc7afe638u;
	x ^= x * 0x8d22f6e6u;
	return x;
}

static inline uint32_t em_qmc_sobol1(uint32_t i)
{
	i ^= (i >> 1) & 0x55555555u;
	i ^= (i >> 2) & 0x33333333u;
	i ^= (i >> 4) & 0x0f0f0f0fu;
	i ^= (i >> 8) & 0x00ff00ffu;
	return i ^ (i >> 16);
}

static inline struct em_qmc_point em_qmc_prepare(uint64_t key, uint32_t index)
{
	return (struct em_qmc_point){ key, em_qmc_reverse(index) };
}

/* Dimensions 2 group and 2 group + 1 of the point, as 32 fraction bits. */
static inline void em_qmc_bits(const struct em_qmc_point *pt, uint32_t group, uint32_t out[2])
{
	/* splitmix64's stream: the group's seeds from the key */
	uint64_t h = em_qmc_mix(pt->key + (group + 1) * 0x9e3779b97f4a7c15u);
	uint64_t h2 = em_qmc_mix(h);
	uint32_t i = em_qmc_reverse(em_qmc_permute(pt->rindex, (uint32_t)h));
	out[0] = em_qmc_reverse(em_qmc_permute(i, (uint32_t)(h >> 32)));
	out[1] = em_qmc_reverse(em_qmc_permute(em_qmc_sobol1(i), (uint32_t)h2));
}

/* Dimensions dim and dim + 1 (dim even) of the point. */
static inline void em_qmc_pair(const struct em_qmc_point *pt, uint32_t dim, double out[2])
{
	uint32_t x[2];
	em_qmc_bits(pt, dim >> 1, x);
	out[0] = (double)x[0] * 0x1p-32;
	out[1] = (double)x[1] * 0x1p-32;
}

#endif
