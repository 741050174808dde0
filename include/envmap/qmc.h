/* qmc.h: the sample sequence every Monte Carlo estimate in envmap draws
 * from: point `index` of a per-key (per texel, per pixel) sequence, any
 * dimension, in [0, 1). A pure function of (key, index, dim): the same
 * bits on any thread, in any order and in any shard of the index range. */
#ifndef ENVMAP_QMC_H
#define ENVMAP_QMC_H

#include <stdint.h>

/* Dimension `dim` of point `index` of the sequence keyed by key. */
double em_qmc_1d(uint64_t key, uint32_t index, uint32_t dim);
/* Dimensions dim and dim + 1 of the same point, as a 2D sample. */
void em_qmc_2d(uint64_t key, uint32_t index, uint32_t dim, double out[2]);

#endif
