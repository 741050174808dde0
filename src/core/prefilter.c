/* prefilter.c: the GGX prefiltered source (filtered importance sampling
 * over the sampler's pyramid), the names, the level roughness mappings and
 * the input clamp. The Lambert half is prefilter_lambert.c. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "envmap/warp.h"
#include "prefilter_def.h"

/* Footprint bias of filtered importance sampling: each sample reads the
 * pyramid over FIS_BIAS times its share of the lobe, 1 / (count pdf)
 * (Colbert and Krivanek's K; cmgen uses 4, one level coarser). Measured
 * on city.exr's 256-face chain against the brute force: 1 halves the
 * mean error of 4 at 256 samples and more (4 blurs the lobe). */
#define FIS_BIAS 1.0
/* The default sample counts (em_prefilter_samples). Measured on city.exr
 * (bench/ibl.sh): the sampler reads about 5 M filtered directions a
 * second a thread, so the budget keeps a level under half a second;
 * levels with 1000 or more samples are within 0.15% mean, 1% worst of
 * the brute force, with 16 to 40 (the first levels of a large chain)
 * about 1% mean, 25-40% worst. */
#define SAMPLES_MIN 16
#define SAMPLES_MAX 2048
#define SAMPLES_LOBE 32
#define SAMPLES_BUDGET 2097152.0
/* The direct sums (narrow lobes). The cut leaves TAIL_FRAC of the GGX
 * weight's half vectors beyond it, to TAIL_SAMPLES samples (which read
 * the pyramid over footprints wider than a texel there), or, where that
 * would take in more than NEAR_MAX texels, up to TAIL_MAX; a level whose
 * sums would cost more than NEAR_BUDGET texel weights in all samples as
 * before. Lobes many input texels wide are summed over bins of the input
 * (the input area-filtered on a cube grid) no wider than BIN_FRAC alpha,
 * where those are at most half as many as the input's texels. Measured
 * on city.exr's 256-face chain (bench/ibl.sh), the narrow levels: 16
 * tail samples 0.26% mean, 3% worst, 24 0.2% and 2%, 32 0.18% and 1.9%
 * at 0.15 s more; bins of alpha / 2 0.1-0.2% mean at twice the time. */
#define TAIL_FRAC 0.02
#define TAIL_MAX 0.1
#define NEAR_MAX 20000.0
#define NEAR_BUDGET 4e8
#define TAIL_SAMPLES 24
#define BIN_FRAC 1.0
/* Light directions per call to the sampler (a stack batch). */
#define BATCH 256

enum em_err em_brdf_parse(const char *name, enum em_brdf *out)
{
	if (name && strcmp(name, "ggx") == 0)
		*out = EM_BRDF_GGX;
	else if (name && strcmp(name, "lambert") == 0)
		*out = EM_BRDF_LAMBERT;
	else
		return EM_ERR_INVALID;
	return EM_OK;
}

const char *em_brdf_name(enum em_brdf b)
{
	return b == EM_BRDF_LAMBERT ? "lambert" : "ggx";
}

enum em_err em_mip_roughness_parse(const char *name, enum em_mip_roughness *out)
{
	if (name && strcmp(name, "cmgen") == 0)
		*out = EM_MIP_CMGEN;
	else if (name && strcmp(name, "linear") == 0)
		*out = EM_MIP_LINEAR;
	else
		return EM_ERR_INVALID;
	return EM_OK;
}

const char *em_mip_roughness_name(enum em_mip_roughness m)
{
	return m == EM_MIP_LINEAR ? "linear" : "cmgen";
}

double em_mip_roughness(enum em_mip_roughness m, int k, int levels)
{
	if (levels <= 1 || k <= 0)
		return 0.0;
	double lod = k >= levels - 1 ? 1.0 : (double)k / (levels - 1);
	if (m == EM_MIP_LINEAR)
		return lod;
	/* lod = 2 r - r^2 = 1 - (1 - r)^2 */
	return 1.0 - sqrt(1.0 - lod);
}

struct em_vec3 em_ggx_sample_h(double u1, double u2, double alpha)
{
	double phi = 2.0 * EM_PI * u1;
	/* (a^2 - 1) as (a - 1)(a + 1): better near a = 1 (as cmgen) */
	double c2 = (1.0 - u2) / (1.0 + (alpha - 1.0) * (alpha + 1.0) * u2);
	double c = sqrt(c2), s = sqrt(fmax(0.0, 1.0 - c2));
	return em_vec3(s * cos(phi), s * sin(phi), c);
}

void em_hammersley(uint32_t i, uint32_t n, double *u1, double *u2)
{
	uint32_t b = i;
	b = (b << 16) | (b >> 16);
	b = ((b & 0x55555555u) << 1) | ((b & 0xaaaaaaaau) >> 1);
	b = ((b & 0x33333333u) << 2) | ((b & 0xccccccccu) >> 2);
	b = ((b & 0x0f0f0f0fu) << 4) | ((b & 0xf0f0f0f0u) >> 4);
	b = ((b & 0x00ff00ffu) << 8) | ((b & 0xff00ff00u) >> 8);
	*u1 = (i + 0.5) / n;
	*u2 = b * 0x1p-32;
}

void em_prefilter_opts_init(struct em_prefilter_opts *o)
{
	memset(o, 0, sizeof *o);
	o->brdf = EM_BRDF_GGX;
	o->face = 256;
}

int em_prefilter_samples(double roughness, int face, int out_face)
{
	/* the lobe's radius 2 alpha in base texels (pi / 2 / face rad each),
	 * squared: about how many texels it covers (half as many samples,
	 * at most SAMPLES_LOBE), or what a level's cost budget (texels times
	 * samples) allows, whichever is more */
	double rho = 2.0 * roughness * roughness * face / (EM_PI / 2.0);
	double n = fmin(0.5 * rho * rho, SAMPLES_LOBE);
	n = fmax(n, SAMPLES_BUDGET / (6.0 * out_face * out_face));
	return n < SAMPLES_MIN ? SAMPLES_MIN : n > SAMPLES_MAX ? SAMPLES_MAX : (int)n;
}

double em_ggx_norm(double alpha)
{
	/* over half vectors with density D(h) <n.h>, as u of em_ggx_sample_h:
	 * dl = 4 <v.h> dh and n.l = 2 (n.h)^2 - 1 for v = n */
	enum { N = 1 << 16 };
	double z = 0.0;
	for (int i = 0; i < N; i++) {
		double u = (i + 0.5) / N;
		double c2 = (1.0 - u) / (1.0 + (alpha - 1.0) * (alpha + 1.0) * u);
		z += 2.0 * c2 > 1.0 ? 4.0 * (2.0 * c2 - 1.0) : 0.0;
	}
	return z / N;
}

void em_prefilter_clamp_image(struct em_image *img, float max)
{
	if (!(max > 0.0f))
		return;
	size_t n = (size_t)img->width * (size_t)img->height;
	#pragma omp parallel for schedule(static)
	for (size_t i = 0; i < n; i++)
		em_clamp_radiance(img->px + 4 * i, max);
}

/* GGX's half vectors beyond theta_h from n carry alpha^2 / (alpha^2 +
 * tan^2 theta_h) of int D(h) <n.h> dh: the u of em_ggx_sample_h at
 * theta_h. */
static double ggx_cdf(double theta_h, double alpha)
{
	double t2 = tan(theta_h) * tan(theta_h);
	return t2 / (alpha * alpha + t2);
}

/* The direct sum's cut angle (n to l) for alpha over an input of
 * `texels`, for an output of out_face: 0 where sampling stays. */
static double direct_cut(double alpha, size_t texels, int out_face)
{
	double th = 2.0 * atan(alpha * sqrt(1.0 / TAIL_FRAC - 1.0));
	double near = (double)texels * 0.5 * (1.0 - cos(th));
	if (near > NEAR_MAX) {
		near = NEAR_MAX;
		th = acos(1.0 - 2.0 * NEAR_MAX / (double)texels);
	}
	if (1.0 - ggx_cdf(0.5 * th, alpha) > TAIL_MAX ||
	    near * 6.0 * out_face * out_face > NEAR_BUDGET)
		return 0.0;
	return fmin(th, EM_PI / 2.0);
}

/* The bins a face edge (a power of 2, at least 32: coarser bins measured
 * 0.3% off at the rough levels) for a lobe of alpha
 * over an input of `texels`; 0: the input's own texels. */
static int bin_res(double alpha, size_t texels)
{
	int res = 32;
	while (EM_PI / 2.0 / res > BIN_FRAC * alpha && res < 65536)
		res *= 2;
	return 6.0 * res * res < 0.5 * (double)texels ? res : 0;
}

/* The level's light directions: Hammersley half vectors reflected about
 * n = v = z, u2 spread over [u0, 1) (u0 > 0: the tail beyond a direct
 * sum's cut); those below the horizon are dropped (their weight N.L would
 * be 0), each kept one's footprint is its share of the tail, (1 - u0) /
 * (count pdf), with pdf(l) = D(h) <n.h> / (4 <v.h>) = D(h) / 4 for n = v.
 * Weights: N.L summing to 1, or with a direct sum the estimate of the
 * tail's int D(h) <n.l> dl, 4 N.L (1 - u0) / count each. */
static enum em_err ggx_init(struct em_prefilter *p, int count, double u0)
{
	bool direct = p->cut.theta > 0.0;
	double alpha = p->o.roughness * p->o.roughness;
	p->l = malloc(((size_t)count + 1) * sizeof *p->l);
	p->w = malloc(((size_t)count + 1) * sizeof *p->w);
	p->fp = malloc(((size_t)count + 1) * sizeof *p->fp);
	if (!p->l || !p->w || !p->fp)
		return EM_ERR_NOMEM;
	double sum = 0.0;
	for (int i = 0; i < count; i++) {
		double u1, u2;
		em_hammersley((uint32_t)i, (uint32_t)count, &u1, &u2);
		struct em_vec3 h = em_ggx_sample_h(u1, u0 + (1.0 - u0) * u2, alpha);
		double nol = 2.0 * h.z * h.z - 1.0;
		if (nol <= 0.0)
			continue;
		double pdf = em_ggx_d(h.z, alpha) / 4.0;
		p->l[p->n] = em_vec3(2.0 * h.z * h.x, 2.0 * h.z * h.y, nol);
		p->w[p->n] = (float)(direct ? 4.0 * nol * (1.0 - u0) / count : nol);
		p->fp[p->n++] = (float)(FIS_BIAS * (1.0 - u0) / (count * pdf));
		sum += nol;
	}
	for (int i = 0; !direct && i < p->n; i++)
		p->w[i] = (float)((double)p->w[i] / sum);
	return EM_OK;
}

void em_prefilter_peaks(const struct em_prefilter *p, struct em_vec3 n, double out[3])
{
	const struct em_prefilter_base *b = p->b;
	bool ggx = p->o.brdf == EM_BRDF_GGX;
	float nx = (float)n.x, ny = (float)n.y, nz = (float)n.z;
	float a2 = (float)(p->o.roughness * p->o.roughness);
	a2 *= a2;
	float ar[EM_PEAK_LANES] = { 0 }, ag[EM_PEAK_LANES] = { 0 }, ab[EM_PEAK_LANES] = { 0 };
	for (int j = 0; j < b->npad; j += EM_PEAK_LANES)
		for (int k = 0; k < EM_PEAK_LANES; k++) {
			float ex = nx - b->pd[0][j + k], ey = ny - b->pd[1][j + k];
			float ez = nz - b->pd[2][j + k];
			float e = ex * ex + ey * ey + ez * ez; /* 2 (1 - n.l) */
			float c = 1.0f - 0.5f * e;
			float w = c > 0.0f ? (ggx ? em_ggx_lane(e, a2) : c) : 0.0f;
			ar[k] += w * b->pe[0][j + k];
			ag[k] += w * b->pe[1][j + k];
			ab[k] += w * b->pe[2][j + k];
		}
	double s[3] = { 0, 0, 0 };
	for (int k = 0; k < EM_PEAK_LANES; k++) {
		s[0] += (double)ar[k];
		s[1] += (double)ag[k];
		s[2] += (double)ab[k];
	}
	/* GGX: D = a^2 / (pi f^2) over the weight's integral; Lambert: E / pi */
	double kk = ggx ? (double)a2 / EM_PI * p->inv_norm : 1.0 / EM_PI;
	for (int c = 0; c < 3; c++)
		out[c] = s[c] * kk;
}

static void ggx_radiance(const void *ctx, int n, const struct em_vec3 *dirs,
			 const float *fp, float *rgba, float *res)
{
	(void)fp;
	const struct em_prefilter *p = ctx;
	struct em_vec3 ld[BATCH];
	float got[4 * BATCH];
	bool direct = p->cut.theta > 0.0;
	double near[BATCH][4];
	for (int i = 0; i < n; i++) {
		if (direct && i % BATCH == 0)
			em_prefilter_near(p->near, &p->cut, pow(p->o.roughness, 4.0),
					  n - i < BATCH ? n - i : BATCH, dirs + i, near);
		struct em_vec3 t, b, nn = dirs[i];
		em_warp_frame(nn, &t, &b);
		double acc[4] = { 0, 0, 0, 0 };
		for (int k0 = 0; k0 < p->n; k0 += BATCH) {
			int m = p->n - k0 < BATCH ? p->n - k0 : BATCH;
			for (int k = 0; k < m; k++) {
				struct em_vec3 l = p->l[k0 + k];
				ld[k] = em_warp_to_world(t, b, nn, l.x, l.y, l.z);
			}
			em_sampler_sample_n(p->b->bg, EM_FILTER_AREA, m, ld, p->fp + k0, got, NULL);
			for (int k = 0; k < m; k++) {
				double w = (double)p->w[k0 + k] * (double)got[4 * k + 3];
				acc[0] += w * (double)got[4 * k];
				acc[1] += w * (double)got[4 * k + 1];
				acc[2] += w * (double)got[4 * k + 2];
				acc[3] += w;
			}
		}
		double pk[3];
		em_prefilter_peaks(p, nn, pk);
		if (direct) /* the three parts over the sum of their weights */
			for (int c = 0; c < 4; c++)
				acc[c] += near[i % BATCH][c] + (c < 3 ? pk[c] : 0.0);
		float *o = rgba + 4 * i;
		double k = acc[3] > 0.0 ? 1.0 / acc[3] : 0.0, kp = direct ? 0.0 : 1.0;
		o[0] = (float)(acc[0] * k + pk[0] * kp);
		o[1] = (float)(acc[1] * k + pk[1] * kp);
		o[2] = (float)(acc[2] * k + pk[2] * kp);
		o[3] = 1.0f;
		if (res)
			res[i] = 0.0f;
	}
}

void em_prefilter_free(struct em_prefilter *p)
{
	if (!p)
		return;
	free(p->l);
	free(p->w);
	free(p->fp);
	em_prefilter_cut_free(&p->cut);
	em_prefilter_index_free(p->binned);
	for (int c = 0; c < 3; c++) {
		free(p->d[c]);
		free(p->lw[c]);
	}
	free(p);
}

enum em_err em_prefilter_create(struct em_prefilter **out,
				const struct em_prefilter_base *b,
				const struct em_prefilter_opts *o)
{
	if (!(o->roughness >= 0.0 && o->roughness <= 1.0) || o->samples < 0 ||
	    o->samples > 65536 || o->face < 1)
		return EM_ERR_RANGE;
	struct em_prefilter *p = calloc(1, sizeof *p);
	if (!p)
		return EM_ERR_NOMEM;
	p->b = b;
	p->o = *o;
	enum em_err e = EM_OK;
	if (o->brdf == EM_BRDF_LAMBERT) {
		e = em_prefilter_lambert_init(p);
	} else if (o->roughness == 0.0) {
		em_source_image(&p->src, &p->img, b->full, EM_FILTER_AREA);
	} else {
		double alpha = o->roughness * o->roughness;
		int count = o->samples ? o->samples
			: em_prefilter_samples(o->roughness, b->face, o->face);
		int res = o->cut == 0.0 ? bin_res(alpha, b->index->n) : 0;
		double th = o->cut > 0.0 ? fmin(o->cut, EM_PI)
			: o->cut < 0.0 ? 0.0
			: direct_cut(alpha, res ? 6 * (size_t)res * res : b->index->n, o->face);
		double u0 = 0.0;
		p->near = b->index;
		if (th > 0.0 && res && (e = em_prefilter_index_bin(&p->binned, b->index, res)) == EM_OK)
			p->near = p->binned;
		if (th > 0.0 && e == EM_OK) {
			e = em_prefilter_cut_init(&p->cut, p->near, th);
			/* nothing beyond a cut at the horizon (n.l <= 0) */
			u0 = th >= EM_PI / 2.0 ? 1.0 : ggx_cdf(0.5 * th, alpha);
			count = u0 >= 1.0 ? 0 : o->samples ? count : TAIL_SAMPLES;
		}
		if (e == EM_OK)
			e = ggx_init(p, count, u0);
		p->inv_norm = th > 0.0 ? 1.0 : 1.0 / em_ggx_norm(alpha);
		p->src.radiance = ggx_radiance;
		p->src.ctx = p;
	}
	if (e != EM_OK) {
		em_prefilter_free(p);
		return e;
	}
	*out = p;
	return EM_OK;
}

void em_prefilter_source(struct em_source *src, const struct em_prefilter *p)
{
	*src = p->src;
}

int em_prefilter_sample_count(const struct em_prefilter *p)
{
	return p->o.brdf == EM_BRDF_GGX ? p->n : 0;
}

double em_prefilter_cut_angle(const struct em_prefilter *p)
{
	return p->cut.theta;
}
