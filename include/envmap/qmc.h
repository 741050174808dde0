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

#endif
