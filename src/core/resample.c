/* resample.c: target texels -> directions -> source -> image, in tiles of
 * a row chunk per thread (OpenMP). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "envmap/resample.h"

#define CHUNK 256
#define MAX_SUB 8
#define SUBCAP 1024 /* sub-samples per call, >= MAX_SUB^2 */

static void image_radiance(const void *ctx, int n, const struct em_vec3 *dirs,
			   const float *fp, float *rgba, float *res)
{
	const struct em_image_source *c = ctx;
	em_sampler_sample_n(c->sampler, c->filter, n, dirs, fp, rgba, res);
}

void em_source_image(struct em_source *src, struct em_image_source *ctx,
		     const struct em_sampler *s, enum em_filter f)
{
	ctx->sampler = s;
	ctx->filter = f;
	src->radiance = image_radiance;
	src->ctx = ctx;
}

void em_resample_opts_init(struct em_resample_opts *o)
{
	memset(o, 0, sizeof *o);
	o->filter = EM_FILTER_AREA;
	o->max_sub = 4;
	o->m[0][0] = o->m[1][1] = o->m[2][2] = 1.0;
	o->scale = 1.0f;
}

/* A rotation or mirror with a unit diagonal is I. */
static bool is_identity(const double m[3][3])
{
	return m[0][0] == 1.0 && m[1][1] == 1.0 && m[2][2] == 1.0;
}

/* d turned by m, or d itself for NULL (the identity, found once). */
static struct em_vec3 apply(const double (*m)[3], struct em_vec3 d)
{
	if (!m)
		return d;
	return em_vec3(m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z,
		       m[1][0] * d.x + m[1][1] * d.y + m[1][2] * d.z,
		       m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z);
}

void em_rotation(double yaw, double pitch, double roll, double m[3][3])
{
	double a = yaw * EM_PI / 180, b = pitch * EM_PI / 180, c = roll * EM_PI / 180;
	double ry[3][3] = { { cos(a), 0, sin(a) }, { 0, 1, 0 }, { -sin(a), 0, cos(a) } };
	double rx[3][3] = { { 1, 0, 0 }, { 0, cos(b), -sin(b) }, { 0, sin(b), cos(b) } };
	double rz[3][3] = { { cos(c), -sin(c), 0 }, { sin(c), cos(c), 0 }, { 0, 0, 1 } };
	double t[3][3], r[3][3];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			t[i][j] = 0;
			for (int k = 0; k < 3; k++)
				t[i][j] += ry[i][k] * rx[k][j];
		}
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			r[i][j] = 0;
			for (int k = 0; k < 3; k++)
				r[i][j] += t[i][k] * rz[k][j];
		}
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			m[i][j] = r[j][i]; /* R^T */
}

void em_mirror(double m[3][3], int axis)
{
	for (int i = 0; i < 3; i++)
		m[i][axis] = -m[i][axis];
}

/* A thread's scratch: small enough (about 64 KiB) for the allocator to
 * reuse between calls instead of mapping fresh pages each band. */
struct work {
	struct em_vec3 texel[CHUNK];
	struct em_vec3 dirs[CHUNK + SUBCAP];
	float fp[CHUNK + SUBCAP];
	float rgba[4 * (CHUNK + SUBCAP)];
	double sa[CHUNK];
	double acc[CHUNK][4];
	float res[CHUNK];
	float omega[CHUNK];
	int count[CHUNK], sub[CHUNK], centre[CHUNK], pend[CHUNK];
	bool ok[CHUNK];
};

static int clamp_sub(const struct em_resample_opts *o)
{
	return o->max_sub < 1 ? 1 : o->max_sub > MAX_SUB ? MAX_SUB : o->max_sub;
}

/* Sub-samples per axis for a texel of solid angle omega over source texels
 * of solid angle in: each covers about 2 x 2 source texels, which its
 * trilinear mip lookup integrates (measured: one sub-sample per source
 * texel was slower and no closer to the input). */
static int subdivisions(double omega, double in, int max)
{
	/* k = round(sqrt(r) / 2) without the square root: k >= m exactly
	 * when r >= (2m - 1)^2 */
	double r = omega / in;
	int k = 1;
	while (k < max && r >= (double)(2 * k + 1) * (2 * k + 1))
		k++;
	return in > 0.0 ? k : 1;
}

/* acc += alpha-weighted radiance of cnt samples, in order. */
static void accumulate(double acc[4], const float *r, int cnt)
{
	for (int i = 0; i < cnt; i++, r += 4) {
		double a = (double)r[3];
		acc[0] += (double)r[0] * a;
		acc[1] += (double)r[1] * a;
		acc[2] += (double)r[2] * a;
		acc[3] += a;
	}
}

/* Samples the npend texels' queued sub-samples in one call and adds each
 * texel's run to its accumulator. */
static void flush(const struct em_source *src, struct work *w, int *ns,
		  int *npend)
{
	float *srgba = w->rgba + 4 * CHUNK;
	if (*ns > 0)
		src->radiance(src->ctx, *ns, w->dirs + CHUNK, w->fp + CHUNK, srgba, NULL);
	*ns = 0;
	for (int p = 0; p < *npend; p++) {
		int c = w->pend[p];
		accumulate(w->acc[c], srgba, w->count[c]);
		srgba += 4 * w->count[c];
	}
	*npend = 0;
}

/* Pass 1 samples every texel once at its centre, which for the area
 * filter also tells the source's resolution there; texels that need k x k
 * sub-samples get a second pass, in batches of at most SUBCAP. */
static void do_chunk(const struct em_source *src, const struct em_layout_geom *g,
		     const struct em_resample_opts *o, struct work *w, int row,
		     int col0, int ncols, struct em_image *out, int out_row)
{
	bool area = o->filter == EM_FILTER_AREA;
	const double (*m)[3] = is_identity(o->m) ? NULL : o->m;
	int n = 0, max = clamp_sub(o);
	em_layout_texel_row(g, col0, row, ncols, w->texel, area ? w->sa : NULL, w->ok);
	bool any = false;
	for (int c = 0; c < ncols; c++)
		any |= w->ok[c];
	if (!any) { /* an empty cross cell: no directions */
		memset(em_image_at(out, col0, out_row), 0, (size_t)ncols * 4 * sizeof(float));
		return;
	}
	for (int c = 0; c < ncols; c++) {
		w->count[c] = 0;
		w->sub[c] = 1;
		w->centre[c] = -1;
		if (!w->ok[c])
			continue;
		w->omega[c] = area ? (float)w->sa[c] : 0.0f;
		w->count[c] = 1;
		w->centre[c] = n;
		w->dirs[n] = apply(m, w->texel[c]);
		w->fp[n++] = w->omega[c];
	}
	if (n > 0)
		src->radiance(src->ctx, n, w->dirs, w->fp, w->rgba, area ? w->res : NULL);
	/* Texels needing more: re-sample them whole, in place of pass 1. */
	int ns = 0, npend = 0;
	for (int c = 0; c < ncols; c++) {
		if (!w->count[c])
			continue;
		int k = area ? subdivisions((double)w->omega[c], (double)w->res[w->centre[c]], max) : 1;
		if (k == 1)
			continue;
		if (ns + k * k > SUBCAP)
			flush(src, w, &ns, &npend);
		float fp = w->omega[c] / (float)(k * k);
		struct em_vec3 *sd = w->dirs + CHUNK;
		float *sfp = w->fp + CHUNK;
		int got = 0;
		for (int b = 0; b < k; b++)
			for (int a = 0; a < k; a++) {
				struct em_vec3 e;
				if (!em_layout_pos_to_dir(g, col0 + c + (a + 0.5) / k,
							  row + (b + 0.5) / k, &e))
					continue;
				sd[ns + got] = apply(m, e);
				sfp[ns + got++] = fp;
			}
		if (got) {
			w->acc[c][0] = w->acc[c][1] = w->acc[c][2] = w->acc[c][3] = 0.0;
			w->sub[c] = k;
			w->count[c] = got;
			w->pend[npend++] = c;
			ns += got;
		} /* else keep the centre sample */
	}
	flush(src, w, &ns, &npend);
	for (int c = 0; c < ncols; c++) {
		float *t = em_image_at(out, col0 + c, out_row);
		if (!w->count[c]) {
			t[0] = t[1] = t[2] = t[3] = 0.0f; /* no direction */
			continue;
		}
		double *acc = w->acc[c];
		if (w->sub[c] == 1) {
			const float *r = w->rgba + 4 * w->centre[c];
			if (r[3] == 1.0f) { /* what accumulate would give, sooner */
				for (int ch = 0; ch < 3; ch++)
					t[ch] = (float)((double)r[ch] * (double)o->scale);
				t[3] = 1.0f;
				continue;
			}
			acc[0] = acc[1] = acc[2] = acc[3] = 0.0;
			accumulate(acc, r, 1);
		}
		double k = acc[3] > 0 ? (double)o->scale / acc[3] : 0.0;
		t[0] = (float)(acc[0] * k);
		t[1] = (float)(acc[1] * k);
		t[2] = (float)(acc[2] * k);
		t[3] = 1.0f;
	}
}

enum em_err em_resample_rows(const struct em_source *src,
			     const struct em_layout_geom *g,
			     const struct em_resample_opts *o, int y0, int n,
			     float *buf)
{
	struct em_image band = { g->width, n, buf };
	int chunks = (g->width + CHUNK - 1) / CHUNK;
	long total = (long)chunks * n;
	bool failed = false;
	#pragma omp parallel
	{
		struct work *w = malloc(sizeof *w);
		if (!w) {
			#pragma omp atomic write
			failed = true;
		}
		#pragma omp for schedule(dynamic, 4)
		for (long t = 0; t < total; t++) {
			if (!w)
				continue;
			/* down a strip of columns, then the next: neighbouring
			 * target rows read neighbouring source texels (cache) */
			int row = (int)(t % n), c0 = (int)(t / n) * CHUNK;
			int nc = g->width - c0 < CHUNK ? g->width - c0 : CHUNK;
			do_chunk(src, g, o, w, y0 + row, c0, nc, &band, row);
		}
		free(w);
	}
	return failed ? EM_ERR_NOMEM : EM_OK;
}

enum em_err em_resample(const struct em_source *src,
			const struct em_layout_geom *g,
			const struct em_resample_opts *o, struct em_image *out)
{
	enum em_err e = em_image_init(out, g->width, g->height, EM_IMAGE_MAX_TEXELS);
	if (e == EM_OK)
		e = em_resample_rows(src, g, o, 0, g->height, out->px);
	if (e != EM_OK)
		em_image_release(out);
	return e;
}
