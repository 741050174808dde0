/* progressive.h: the per-texel sample driver of Monte Carlo targets (the
 * bake). A target layout enumerates its texels; a keyed source gives
 * radiance for batches of directions, each with the (key, sample index)
 * of its sequence (qmc.h), so the source draws its own dimensions from
 * the same point. Texel t's key is em_progressive_key(seed, t); sample
 * i's position in the texel (a box filter over its footprint) is
 * em_qmc_2d(key, i, 0). Each texel accumulates, in double and in index
 * order, the sum and sum of squares of its samples: the result is the
 * same bits with any number of threads and in any order of passes, and
 * disjoint index ranges (shards) combine by their sample counts. */
#ifndef ENVMAP_PROGRESSIVE_H
#define ENVMAP_PROGRESSIVE_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "envmap/err.h"
#include "envmap/image.h"
#include "envmap/layout.h"
#include "envmap/vec.h"

struct em_keyed_source {
	/* rgb[3 i]: radiance along unit direction dirs[i], drawn as sample
	 * index[i] of the sequence keyed keys[i] (the source takes
	 * dimensions 2 and up; 0 and 1 were the footprint). Called
	 * concurrently: ctx may change only statistics counters (atomics). */
	void (*radiance)(const void *ctx, int n, const struct em_vec3 *dirs,
			 const uint64_t *keys, const uint32_t *index, double *rgb);
	const void *ctx;
};

/* What a run has done so far, for a progress display on another thread
 * (the caller sets total, em_progressive_total, before the run). */
struct em_progress {
	_Atomic uint64_t done;  /* samples drawn */
	_Atomic uint64_t total; /* at most this many */
};

/* Adaptive sampling: samples before a texel's first check (or spp, if
 * fewer); checks follow at every doubling. */
#define EM_PROGRESSIVE_MIN_SPP 16

struct em_progressive_opts {
	uint64_t seed;
	uint32_t first;  /* index of the first sample (a shard's start): 0 */
	uint32_t spp;    /* samples per texel, first .. first + spp - 1; the
			  * most a texel gets under noise or seconds: 1 */
	bool centre;     /* one sample through each texel's centre instead of
			  * em_qmc_2d (a whole bake of 1 spp): false */
	double noise;    /* > 0: a texel stops at the first check where its
			  * relative standard error (em_progressive_rse) is
			  * <= noise */
	uint32_t min_spp; /* adaptive: the first check; 0: EM_PROGRESSIVE_MIN_SPP */
	double seconds;  /* > 0: progressive passes (1, 2, 4 ... samples per
			  * texel) until spp or this budget; the first pass is
			  * always whole, a later one cut short leaves some
			  * texels one pass behind */
	float scale;     /* factor on the stored means and errors: 1 */
	struct em_progress *progress; /* may be NULL */
};

void em_progressive_opts_init(struct em_progressive_opts *o);

/* What runs did, added up over calls (zero it first). */
struct em_progressive_stats {
	uint64_t texels, samples;  /* texels with a direction; samples drawn */
	uint32_t spp_min, spp_max; /* samples drawn per such texel (min valid
				    * when texels > 0) */
	int passes;                /* the most of any call */
	bool out_of_time;          /* seconds ended some call before spp */
};

/* Rows y0 .. y0 + n - 1 of target g from src: into mean (n * width RGBA,
 * rows contiguous) the mean of each texel's samples times scale with
 * alpha 1, or 0 with alpha 0 where the texel has no direction or no
 * sample had one; into error (the same shape; NULL: none) the standard
 * error of that mean, RGB (0 below 2 samples). Rows are independent:
 * any split into calls gives the same bits, except that seconds is a
 * budget per call. EM_ERR_NOMEM (then st is unchanged), EM_ERR_INVALID
 * (spp 0). */
enum em_err em_progressive_rows(const struct em_keyed_source *src,
				const struct em_layout_geom *g,
				const struct em_progressive_opts *o, int y0, int n,
				float *mean, float *error, struct em_progressive_stats *st);
/* Texels of g with a direction, times o's spp: what the progress counter
 * reaches without a budget. One pass over g's texels. */
uint64_t em_progressive_total(const struct em_layout_geom *g,
			      const struct em_progressive_opts *o);

/* The key of texel (col, row) of a width-wide target. */
uint64_t em_progressive_key(uint64_t seed, int col, int row, int width);
/* How many of samples first .. first + n - 1 of texel (col, row) have a
 * direction, as a run with o's seed and centre draws them (0 for a texel
 * without a direction): the weight of a shard's mean in a merge. */
uint32_t em_progressive_valid(const struct em_layout_geom *g,
			      const struct em_progressive_opts *o, int col, int row,
			      uint32_t first, uint32_t n);
/* Texel by texel, the means of n runs over disjoint sample ranges of one
 * target (shards: run k drew o's samples first[k] .. first[k] +
 * count[k] - 1, o otherwise the same), weighed by the samples each drew
 * there (em_progressive_valid): what one run of them all gives, to float
 * rounding. in[k] and out: g's RGBA texels; out may be in[0]. */
void em_progressive_combine(const struct em_layout_geom *g,
			    const struct em_progressive_opts *o, int n,
			    const uint32_t *first, const uint32_t *count,
			    const float *const *in, float *out);
/* The relative standard error of a mean of n samples of luminance with
 * sum s and sum of squares q: sqrt(var / n) / mean, var the unbiased
 * sample variance; 0 when every sample is 0, infinite below 2 samples or
 * for a mean <= 0 with some variance. */
double em_progressive_rse(double s, double q, uint32_t n);

#endif
