/* progressive.c: the per-texel sample driver (progressive.h): passes over
 * tiles of a row's texels (OpenMP), each drawing a texel's next samples
 * in index order into its double accumulators. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "envmap/clock.h"
#include "envmap/progressive.h"
#include "envmap/qmc.h"

enum {
	TILE = 64,   /* texels of a row per task */
	BATCH = 256, /* samples per source call (the bake splits them into
		      * its 64-ray packets) */
};

/* Per texel: sums of RGB, of their squares and of luminance squared;
 * samples drawn and samples that had a direction. */
struct acc {
	double s[3], q[3], yq;
	uint32_t drawn, n;
	bool done;
};

struct tile_work {
	struct em_vec3 centre[TILE];
	bool ok[TILE];
	struct em_vec3 dirs[BATCH];
	uint64_t keys[BATCH];
	uint32_t index[BATCH];
	int texel[BATCH]; /* which of the tile's texels */
	double rgb[3 * BATCH];
	struct acc acc[TILE]; /* the tile's own, when no pass follows */
};

void em_progressive_opts_init(struct em_progressive_opts *o)
{
	memset(o, 0, sizeof *o);
	o->spp = 1;
	o->scale = 1.0f;
}

/* Rec. 709 luminance: what --noise measures. */
static double luma(const double c[3])
{
	return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

uint64_t em_progressive_key(uint64_t seed, int col, int row, int width)
{
	/* murmur3's finaliser over seed and texel index */
	uint64_t z = seed * 0xd6e8feb86659fd93u + ((uint64_t)row * (uint64_t)width + (uint64_t)col);
	for (int i = 0; i < 2; i++) {
		z ^= z >> 33;
		z *= i ? 0xc4ceb9fe1a85ec53u : 0xff51afd7ed558ccdu;
	}
	return z ^ (z >> 33);
}

/* Sample i's direction in texel (col, row), false when it has none. */
static bool sample_dir(const struct em_layout_geom *g, const struct em_progressive_opts *o,
		       uint64_t key, uint32_t i, int col, int row, struct em_vec3 *d)
{
	double u[2] = { 0.5, 0.5 };
	if (!o->centre)
		em_qmc_2d(key, i, 0, u);
	return em_layout_pos_to_dir(g, col + u[0], row + u[1], d);
}

uint32_t em_progressive_valid(const struct em_layout_geom *g,
			      const struct em_progressive_opts *o, int col, int row,
			      uint32_t first, uint32_t n)
{
	struct em_vec3 d;
	if (!em_layout_texel_to_dir(g, col, row, &d))
		return 0;
	if (o->centre || !em_layout_has_empty_texels(g->layout))
		return n; /* the centre, or every position, has a direction */
	uint64_t key = em_progressive_key(o->seed, col, row, g->width);
	uint32_t v = 0;
	for (uint32_t i = 0; i < n; i++)
		v += sample_dir(g, o, key, first + i, col, row, &d);
	return v;
}

/* The sample variance of n samples of sum s and sum of squares q (n > 1),
 * not below 0 for rounding. */
static double variance(double s, double q, uint32_t n)
{
	return fmax(0.0, (q - s * (s / n)) / (n - 1));
}

double em_progressive_rse(double s, double q, uint32_t n)
{
	if (s == 0 && q == 0)
		return 0;
	if (n < 2)
		return (double)INFINITY;
	double m = s / n, var = variance(s, q, n);
	if (var == 0)
		return 0;
	return m > 0 ? sqrt(var / n) / m : (double)INFINITY;
}

/* Adds the batch's samples to their texels' sums, in order. */
static void add_batch(const struct em_keyed_source *src, struct tile_work *w, int nb,
		      struct acc *a)
{
	if (nb == 0)
		return;
	src->radiance(src->ctx, nb, w->dirs, w->keys, w->index, w->rgb);
	for (int k = 0; k < nb; k++) {
		struct acc *t = a + w->texel[k];
		const double *c = w->rgb + 3 * k;
		double y = luma(c);
		for (int ch = 0; ch < 3; ch++) {
			t->s[ch] += c[ch];
			t->q[ch] += c[ch] * c[ch];
		}
		t->yq += y * y;
		t->n++;
	}
}

/* What a tile's texels came to, for the statistics. */
struct tile_stat {
	uint64_t texels, samples;
	uint32_t lo, hi;
};

/* Texel t's mean and standard error, times k, into m and e (NULL: none);
 * zero with alpha 0 without samples. */
static void store(const struct acc *t, double k, float *m, float *e)
{
	memset(m, 0, 4 * sizeof *m);
	if (e)
		memset(e, 0, 4 * sizeof *e);
	if (!t->n)
		return;
	for (int ch = 0; ch < 3; ch++) {
		double mu = t->s[ch] / t->n;
		m[ch] = (float)(mu * k);
		if (e && t->n > 1) {
			double var = variance(t->s[ch], t->q[ch], t->n);
			e[ch] = (float)(sqrt(var / t->n) * k);
		}
	}
	m[3] = 1.0f;
	if (e)
		e[3] = 1.0f;
}

/* Takes the tile's texels (acc a, texel col0 .. col0 + n - 1 of row) to
 * `target` samples each and stores their means (m) and errors (e, or
 * NULL) as they stand, with the tile's counts in *ts: each pass leaves
 * the output whole, so a pass the budget cuts short needs no more.
 * Returns the samples drawn. */
static uint64_t do_tile(const struct em_keyed_source *src, const struct em_layout_geom *g,
			const struct em_progressive_opts *o, struct tile_work *w,
			struct acc *a, int row, int col0, int n, uint32_t target,
			float *m, float *e, struct tile_stat *ts)
{
	em_layout_texel_row(g, col0, row, n, w->centre, NULL, w->ok);
	int nb = 0;
	uint64_t drawn = 0;
	for (int c = 0; c < n; c++) {
		struct acc *t = a + c;
		if (!w->ok[c] || t->done)
			continue;
		uint64_t key = em_progressive_key(o->seed, col0 + c, row, g->width);
		for (; t->drawn < target; t->drawn++, drawn++) {
			uint32_t i = o->first + t->drawn;
			struct em_vec3 d = w->centre[c];
			if (!o->centre && !sample_dir(g, o, key, i, col0 + c, row, &d))
				continue;
			if (nb == BATCH) {
				add_batch(src, w, nb, a);
				nb = 0;
			}
			w->dirs[nb] = d;
			w->keys[nb] = key;
			w->index[nb] = i;
			w->texel[nb++] = c;
		}
	}
	add_batch(src, w, nb, a);
	*ts = (struct tile_stat){ 0, 0, UINT32_MAX, 0 };
	for (int c = 0; c < n; c++) {
		const struct acc *t = a + c;
		store(t, (double)o->scale, m + 4 * c, e ? e + 4 * c : NULL);
		if (t->drawn) {
			ts->texels++;
			ts->samples += t->drawn;
			ts->lo = t->drawn < ts->lo ? t->drawn : ts->lo;
			ts->hi = t->drawn > ts->hi ? t->drawn : ts->hi;
		}
	}
	return drawn;
}

/* One pass over the rows' tiles (acc: the rows' accumulators; mean,
 * error: their outputs; ts: one per tile), each texel to `target`
 * samples; false when the deadline came first. */
static bool pass(const struct em_keyed_source *src, const struct em_layout_geom *g,
		 const struct em_progressive_opts *o, struct acc *acc, int y0, int nrows,
		 uint32_t target, double deadline, float *mean, float *error,
		 struct tile_stat *ts, bool *nomem)
{
	int tiles_x = (g->width + TILE - 1) / TILE;
	long total = (long)tiles_x * nrows;
	bool late = false;
	#pragma omp parallel
	{
		struct tile_work *w = malloc(sizeof *w);
		if (!w) {
			#pragma omp atomic write
			*nomem = true;
		}
		#pragma omp for schedule(dynamic, 1)
		for (long t = 0; t < total; t++) {
			bool stop;
			#pragma omp atomic read
			stop = late;
			if (!w || stop)
				continue;
			if (deadline > 0 && em_clock_now() >= deadline) {
				#pragma omp atomic write
				late = true;
				continue;
			}
			int r = (int)(t / tiles_x), c0 = (int)(t % tiles_x) * TILE;
			int n = g->width - c0 < TILE ? g->width - c0 : TILE;
			size_t at = (size_t)r * g->width + c0;
			struct acc *a = acc ? acc + at : memset(w->acc, 0, sizeof w->acc);
			uint64_t d = do_tile(src, g, o, w, a, y0 + r, c0, n, target,
					     mean + 4 * at, error ? error + 4 * at : NULL, ts + t);
			if (o->progress)
				atomic_fetch_add_explicit(&o->progress->done, d,
							  memory_order_relaxed);
		}
		free(w);
	}
	return !late;
}

/* The adaptive check after a pass: a texel stops when its error and its
 * row neighbours' are within o->noise (as Cycles dilates the texels not
 * converged: an edge only one texel saw in its first samples still
 * keeps its neighbourhood going). Rows only, so that rows stay
 * independent. Returns whether any texel goes on. */
static bool converge(const struct em_progressive_opts *o, struct acc *acc, int width,
		     int nrows, bool *ok)
{
	bool more = false;
	for (int r = 0; r < nrows; r++) {
		struct acc *a = acc + (size_t)r * width;
		for (int c = 0; c < width; c++)
			ok[c] = a[c].done ||
				em_progressive_rse(luma(a[c].s), a[c].yq, a[c].n) <= o->noise;
		for (int c = 0; c < width; c++) {
			a[c].done = ok[c] && (c == 0 || ok[c - 1]) && (c == width - 1 || ok[c + 1]);
			more |= !a[c].done;
		}
	}
	return more;
}

enum em_err em_progressive_rows(const struct em_keyed_source *src,
				const struct em_layout_geom *g,
				const struct em_progressive_opts *o, int y0, int n,
				float *mean, float *error, struct em_progressive_stats *st)
{
	if (o->spp < 1)
		return EM_ERR_INVALID;
	size_t ntex = (size_t)g->width * (size_t)n;
	long tiles = (long)((g->width + TILE - 1) / TILE) * n;
	/* the sums outlive a pass only when another may follow (--noise,
	 * --time); one pass keeps each tile's in its work area (a band's
	 * zeroed pages were 14% of an albedo bake's time). Else zeroed huge
	 * pages: a band's sums are megabytes, touched once */
	bool one_pass = !(o->noise > 0) && !(o->seconds > 0);
	struct acc *acc = one_pass ? NULL : em_big_alloc(ntex * sizeof *acc);
	struct tile_stat *ts = malloc((size_t)tiles * sizeof *ts);
	bool *ok = malloc((size_t)g->width * sizeof *ok);
	if ((!one_pass && !acc) || !ts || !ok) {
		em_big_free(acc, ntex * sizeof *acc);
		free(ts);
		free(ok);
		return EM_ERR_NOMEM;
	}
	uint32_t min = o->min_spp ? o->min_spp : EM_PROGRESSIVE_MIN_SPP;
	uint32_t target = o->noise > 0 ? min : o->seconds > 0 ? 1 : o->spp;
	double deadline = o->seconds > 0 ? em_clock_now() + o->seconds : 0;
	bool nomem = false, late = false;
	int passes = 0;
	for (;;) {
		target = target < o->spp ? target : o->spp;
		passes++;
		/* the first pass is whole: every texel gets a sample */
		if (!pass(src, g, o, acc, y0, n, target, passes > 1 ? deadline : 0, mean, error,
			  ts, &nomem)) {
			late = true;
			break;
		}
		if (nomem || target == o->spp ||
		    (o->noise > 0 && !converge(o, acc, g->width, n, ok)))
			break;
		target = target > o->spp / 2 ? o->spp : 2 * target;
	}
	for (long t = 0; !nomem && t < tiles; t++) {
		if (!ts[t].texels)
			continue;
		st->spp_min = !st->texels || ts[t].lo < st->spp_min ? ts[t].lo : st->spp_min;
		st->spp_max = ts[t].hi > st->spp_max ? ts[t].hi : st->spp_max;
		st->texels += ts[t].texels;
		st->samples += ts[t].samples;
	}
	if (!nomem) {
		st->passes = passes > st->passes ? passes : st->passes;
		st->out_of_time |= late;
	}
	em_big_free(acc, ntex * sizeof *acc);
	free(ts);
	free(ok);
	return nomem ? EM_ERR_NOMEM : EM_OK;
}

uint64_t em_progressive_total(const struct em_layout_geom *g,
			      const struct em_progressive_opts *o)
{
	uint64_t texels = 0;
	for (int row = 0; row < g->height; row++)
		for (int col = 0; col < g->width; col++) {
			struct em_vec3 d;
			texels += em_layout_texel_to_dir(g, col, row, &d);
		}
	return texels * o->spp;
}

void em_progressive_combine(const struct em_layout_geom *g,
			    const struct em_progressive_opts *o, int n,
			    const uint32_t *first, const uint32_t *count,
			    const float *const *in, float *out)
{
	#pragma omp parallel for schedule(dynamic, 4)
	for (int row = 0; row < g->height; row++)
		for (int col = 0; col < g->width; col++) {
			size_t at = 4 * ((size_t)row * g->width + col);
			double sum[3] = { 0, 0, 0 }, w = 0;
			for (int k = 0; k < n; k++) {
				double v = em_progressive_valid(g, o, col, row, first[k], count[k]);
				for (int c = 0; c < 3; c++)
					sum[c] += v * (double)in[k][at + c];
				w += v;
			}
			for (int c = 0; c < 3; c++)
				out[at + c] = w > 0 ? (float)(sum[c] / w) : 0.0f;
			out[at + 3] = w > 0 ? 1.0f : 0.0f;
		}
}
