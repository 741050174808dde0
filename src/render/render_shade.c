/* render_shade.c: the environment-mapped materials (the split sum):
 * mirror, the map along the reflection over its pixel's footprint; GGX,
 * the map prefiltered at the material's roughness times the DFG terms;
 * Lambert, the prefiltered irradiance E / pi. And the box proxy. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "envmap/dfg.h"
#include "envmap/prefilter.h"
#include "envmap/resample.h"
#include "render_def.h"

/* The irradiance is smooth: a small cube holds it, bilinear between its
 * texels (city_128x64_dwab.exr against the brute force, face 32: 1.26%
 * worst, 64: 0.51%). Its base: the map at face 128 at most (a 2048 x
 * 1024 HDRI's irradiance from it is 69 dB from the one from the map
 * itself; an area-filtered cube of the map's own resolution loses some
 * 0.5% of a sun's energy: city_128x64_dwab.exr, 0.58% mean error). */
#define LAMBERT_FACE 64
#define LAMBERT_BASE 128

/* The GGX level's face edge for roughness r over an input of face edge
 * in_face: wide enough for the lobe to span a few texels, at most 256 and
 * at most in_face, at least 8. */
static int ggx_face(double r, int in_face)
{
	/* the lobe's width is about alpha radians; a face texel spans about
	 * (pi / 2) / face: some 2 texels across the lobe */
	double alpha = r * r, want = alpha > 0.0 ? EM_PI / alpha : 1e9;
	int face = 8;
	while (face < 256 && face < want)
		face *= 2;
	if (face > in_face)
		face = in_face;
	return face < 1 ? 1 : face;
}

enum em_err em_render_cube(const struct em_source *src, int face, bool mips,
			   struct em_sampler **out)
{
	struct em_layout_geom g;
	struct em_resample_opts ro;
	struct em_image img = { 0, 0, NULL };
	enum em_err e = em_layout_geom_init(&g, EM_LAYOUT_FACES, face);
	em_resample_opts_init(&ro);
	if (e == EM_OK)
		e = em_resample(src, &g, &ro, &img);
	if (e == EM_OK)
		e = em_sampler_create(out, &img, &g, mips);
	em_image_release(&img);
	return e;
}

/* One prefiltered cube (GGX at roughness or Lambert) of face `face` from
 * a base of face `base_face`, as a bilinear sampler. A map finer than the
 * base is first brought down to its size (the area filter): the base's
 * own work (its index of the input's texels, its peaks) then scales with
 * the level, not with the input (a 2048 x 1024 HDRI costs it 1.1 s at
 * full size, 0.05 s at face 128). */
static enum em_err prefiltered(struct em_render *r, enum em_brdf brdf, int face,
			       int base_face)
{
	struct em_prefilter_base *b = NULL;
	struct em_prefilter *pf = NULL;
	struct em_prefilter_opts po;
	struct em_image_source ictx;
	struct em_source src;
	struct em_sampler *small = NULL;
	em_source_image(&src, &ictx, r->map, EM_FILTER_AREA);
	bool finer = base_face < em_layout_face_size(em_sampler_geom(r->map));
	/* a base of the map itself is the same for every render of it */
	struct em_render_base *sh = finer ? NULL : r->shared;
	enum em_err e = finer ? em_render_cube(&src, base_face, true, &small) : EM_OK;
	if (sh && sh->b && sh->face == base_face)
		b = sh->b;
	else if (e == EM_OK)
		e = em_prefilter_base_create(&b, small ? small : r->map, base_face);
	if (e == EM_OK && sh && !sh->b) {
		sh->face = base_face;
		sh->b = b;
	}
	em_sampler_free(small);
	em_prefilter_opts_init(&po);
	po.brdf = brdf;
	po.roughness = r->o.mat.roughness;
	po.face = face;
	if (e == EM_OK)
		e = em_prefilter_create(&pf, b, &po);
	if (e == EM_OK) {
		em_prefilter_source(&src, pf);
		e = em_render_cube(&src, face, false, &r->level);
	}
	em_prefilter_free(pf);
	if (!sh || sh->b != b)
		em_prefilter_base_free(b);
	return e;
}

/* The DFG entries at roughness a, each computed once a process: a
 * sheet's maps all ask for the same two (18 ms of 380 ms a map). */
static void dfg_table(double a, double dfg[EM_RENDER_DFG_N][2])
{
	enum { CACHED = 4 };
	static struct {
		double a, dfg[EM_RENDER_DFG_N][2];
	} cache[CACHED];
	static int ncached;
	bool hit = false;
	#pragma omp critical(em_render_dfg)
	for (int k = 0; k < ncached && !hit; k++)
		if ((hit = cache[k].a == a))
			memcpy(dfg, cache[k].dfg, sizeof cache[k].dfg);
	if (hit)
		return;
	#pragma omp parallel for schedule(static)
	for (int i = 0; i < EM_RENDER_DFG_N; i++)
		em_dfg((i + 0.5) / EM_RENDER_DFG_N, a, false, EM_DFG_SAMPLES, dfg[i]);
	#pragma omp critical(em_render_dfg)
	if (ncached < CACHED) {
		cache[ncached].a = a;
		memcpy(cache[ncached++].dfg, dfg, sizeof cache[0].dfg);
	}
}

enum em_err em_render_shade_init(struct em_render *r)
{
	const struct em_mat *m = &r->o.mat;
	int in_face = em_layout_face_size(em_sampler_geom(r->map));
	if (m->kind == EM_MAT_LAMBERT) {
		int face = r->o.face > 0 ? r->o.face : LAMBERT_FACE;
		return prefiltered(r, EM_BRDF_LAMBERT, face, in_face < LAMBERT_BASE ? in_face
										 : LAMBERT_BASE);
	}
	if (m->kind != EM_MAT_GGX)
		return EM_OK;
	dfg_table(m->roughness, r->dfg);
	if (m->roughness == 0.0)
		return EM_OK; /* a polished ball: the map itself, as the mirror */
	int face = r->o.face > 0 ? r->o.face : ggx_face(m->roughness, in_face);
	int base = 2 * face < in_face ? 2 * face : in_face;
	return prefiltered(r, EM_BRDF_GGX, face, base);
}

void em_render_shade_release(struct em_render *r)
{
	em_sampler_free(r->level);
	r->level = NULL;
}

/* Where the ray p + t d (p inside) leaves the box, from the probe. */
struct em_vec3 em_render_parallax(const struct em_render *r, struct em_vec3 p,
				  struct em_vec3 d)
{
	if (!r->o.proxy)
		return d;
	const double pc[3] = { p.x, p.y, p.z }, dc[3] = { d.x, d.y, d.z };
	double t = INFINITY;
	for (int k = 0; k < 3; k++) {
		if (pc[k] < r->o.box_min[k] || pc[k] > r->o.box_max[k])
			return d; /* outside the proxy: nothing to correct */
		if (dc[k] != 0.0) {
			double tk = ((dc[k] > 0.0 ? r->o.box_max[k] : r->o.box_min[k]) - pc[k]) / dc[k];
			t = tk < t ? tk : t;
		}
	}
	struct em_vec3 q = em_vec3_sub(em_vec3_add(p, em_vec3_scale(d, t)), r->o.origin);
	return em_vec3_normalize(&q) ? q : d;
}

void em_render_shade_map(const struct em_render *r, struct em_vec3 p, struct em_vec3 n,
			 struct em_vec3 wo, struct em_vec3 refl, double fp,
			 struct em_render_tap *tap)
{
	const struct em_mat *m = &r->o.mat;
	/* the direction the map is read along, through the proxy once */
	struct em_vec3 d = refl;
	*tap = (struct em_render_tap){ r->map, EM_FILTER_AREA, d, (float)fp,
				       { m->color[0], m->color[1], m->color[2] } };
	if (m->kind == EM_MAT_LAMBERT) {
		tap->s = r->level;
		tap->f = EM_FILTER_BILINEAR;
		d = n;
	} else if (m->kind == EM_MAT_GGX) {
		/* the lobe leans from R towards n as it widens (off-specular
		 * peak): its dominant direction, mix(R, n, alpha) as Filament
		 * reads its prefiltered levels */
		double a = m->roughness * m->roughness;
		struct em_vec3 dom = em_vec3_add(em_vec3_scale(refl, 1.0 - a), em_vec3_scale(n, a));
		if (em_vec3_normalize(&dom))
			d = dom;
		if (r->level) {
			tap->s = r->level;
			tap->f = EM_FILTER_BILINEAR;
		}
		/* Er = f0 x + y, x and y linear in n.v between the entries */
		double u = fmin(fmax(em_vec3_dot(n, wo), 0.0), 1.0) * EM_RENDER_DFG_N - 0.5;
		int i = (int)floor(u);
		double w = u - i;
		int i0 = i < 0 ? 0 : i, i1 = i + 1 > EM_RENDER_DFG_N - 1 ? EM_RENDER_DFG_N - 1 : i + 1;
		double x = r->dfg[i0][0] + w * (r->dfg[i1][0] - r->dfg[i0][0]);
		double y = r->dfg[i0][1] + w * (r->dfg[i1][1] - r->dfg[i0][1]);
		for (int c = 0; c < 3; c++)
			tap->k[c] = m->color[c] * x + y;
	}
	tap->d = em_render_parallax(r, p, d);
}

void em_render_map_radiance(const void *ctx, struct em_vec3 org, struct em_vec3 dir,
			    uint64_t key, uint32_t index, uint32_t dim0, double L[3])
{
	const struct em_render *r = ctx;
	(void)key;
	(void)index;
	(void)dim0;
	float c[4];
	em_sampler_sample(r->map, EM_FILTER_BILINEAR, em_render_parallax(r, org, dir), 0.0, c);
	for (int k = 0; k < 3; k++)
		L[k] = (double)c[k];
}
