/* shade.c: what a ray brings back: surfaces at hits (materials and
 * textures), the background, and path-traced radiance: Lambertian
 * diffuse, emission, perfect mirrors (illum 3 and 5), next-event
 * estimation on the emissive triangles (light.c) combined with BSDF
 * sampling by the power heuristic, throughput-based Russian roulette from
 * `rr_depth`, at most `max_bounces`; every random number is a dimension
 * of the sample sequence (qmc.h). */
#include <math.h>
#include <string.h>

#include "bake_impl.h"
#include "envmap/qmc.h"
#include "envmap/warp.h"
#include "light.h"

/* Bilinear, repeating, v up (OBJ's texture coordinates). */
static void tex_sample(const struct tex *t, double u, double v, double out[3])
{
	int w = t->img.width, h = t->img.height;
	double x = (u - floor(u)) * w - 0.5, y = (1.0 - (v - floor(v))) * h - 0.5;
	double x0 = floor(x), y0 = floor(y), ax = x - x0, ay = y - y0;
	out[0] = out[1] = out[2] = 0;
	for (int k = 0; k < 4; k++) {
		int i = ((int)x0 + (k & 1)) % w, j = ((int)y0 + (k >> 1)) % h;
		i += i < 0 ? w : 0;
		j += j < 0 ? h : 0;
		double wgt = (k & 1 ? ax : 1 - ax) * (k & 2 ? ay : 1 - ay);
		const float *p = em_image_at(&t->img, i, j);
		for (int c = 0; c < 3; c++)
			out[c] += wgt * (double)p[c];
	}
}

/* ---- surface at a hit ---- */

static void tri_uv(const struct em_mesh *m, uint32_t t, double u, double v,
		   double uv[2])
{
	uv[0] = uv[1] = 0;
	if (!m->tri_uv)
		return;
	const uint32_t *ix = m->tri_uv + 3 * (size_t)t;
	double w[3] = { 1 - u - v, u, v };
	for (int k = 0; k < 3; k++)
		if (ix[k] != EM_OBJ_NONE)
			for (int c = 0; c < 2; c++)
				uv[c] += w[k] * (double)m->uv[2 * (size_t)ix[k] + c];
}

/* The emitted radiance of triangle t at barycentrics u, v (of material
 * mat, index mi, texture coordinates uv when have_uv). */
static void emission_at(const struct em_bake *b, const struct em_material *mat, int32_t mi,
			const double uv[2], bool have_uv, double ke[3])
{
	if (mi >= 0 && have_uv && b->ke_tex[mi]) {
		double c[3];
		tex_sample(b->ke_tex[mi], uv[0], uv[1], c);
		for (int k = 0; k < 3; k++)
			ke[k] = bake_ke_factor(mat, k) * c[k];
		return;
	}
	for (int k = 0; k < 3; k++)
		ke[k] = (double)mat->ke[k];
}

/* Only the emission of triangle t at u, v: what a light sample needs. */
static void emission_of(const struct em_bake *b, uint32_t t, double u, double v, double ke[3])
{
	const struct em_mesh *m = b->m;
	int32_t mi = m->tri_mat[t];
	double uv[2] = { 0, 0 };
	bool have_uv = m->tri_uv != NULL && mi >= 0 && b->ke_tex[mi];
	if (have_uv)
		tri_uv(m, t, u, v, uv);
	emission_at(b, em_mesh_tri_material(m, t), mi, uv, have_uv, ke);
}

static void material_at(const struct em_bake *b, uint32_t t, double u, double v,
			struct surf *s)
{
	const struct em_mesh *m = b->m;
	const struct em_material *mat = em_mesh_tri_material(m, t);
	int32_t mi = m->tri_mat[t];
	double uv[2] = { 0, 0 }, c[3];
	/* the coordinates only for a texture to look up */
	bool have_uv = m->tri_uv != NULL && mi >= 0 && (b->kd_tex[mi] || b->ke_tex[mi]);
	if (have_uv)
		tri_uv(m, t, u, v, uv);
	for (int k = 0; k < 3; k++) {
		s->kd[k] = (double)mat->kd[k];
		s->ks[k] = (double)mat->ks[k];
	}
	if (mi >= 0 && have_uv && b->kd_tex[mi]) {
		tex_sample(b->kd_tex[mi], uv[0], uv[1], c);
		for (int k = 0; k < 3; k++)
			s->kd[k] *= c[k];
	}
	emission_at(b, mat, mi, uv, have_uv, s->ke);
	s->mirror = mat->illum == 3 || mat->illum == 5;
	s->emits = s->ke[0] > 0 || s->ke[1] > 0 || s->ke[2] > 0;
}

void em_shade_surface(const struct em_bake *b, struct em_vec3 org,
		      struct em_vec3 dir, const struct em_hit *h, struct surf *s)
{
	const struct em_mesh *m = b->m;
	s->p = em_vec3_add(org, em_vec3_scale(dir, (double)h->t));
	s->ng = em_vec3_from_float(h->ng);
	em_vec3_unit(&s->ng);
	if (em_vec3_dot(s->ng, dir) > 0) /* two-sided: face the viewer */
		s->ng = em_vec3_scale(s->ng, -1.0);
	s->n = s->ng;
	if (m->tri_nrm) {
		const uint32_t *ix = m->tri_nrm + 3 * (size_t)h->tri;
		double w[3] = { (double)(1 - h->u - h->v), (double)h->u, (double)h->v };
		struct em_vec3 n = em_vec3(0, 0, 0);
		bool ok = true;
		for (int k = 0; k < 3; k++) {
			if (ix[k] == EM_OBJ_NONE) {
				ok = false;
				break;
			}
			n = em_vec3_add(n, em_vec3_scale(em_vec3_from_float(m->nrm + 3 * (size_t)ix[k]),
							  w[k]));
		}
		if (ok && em_vec3_unit(&n))
			s->n = em_vec3_dot(n, s->ng) < 0 ? em_vec3_scale(n, -1.0) : n;
	}
	material_at(b, h->tri, (double)h->u, (double)h->v, s);
}

void em_shade_background(const struct em_bake *b, struct em_vec3 dir, double out[3])
{
	if (!b->o.bg_map) {
		for (int k = 0; k < 3; k++)
			out[k] = (double)b->o.background[k];
		return;
	}
	float c[4];
	struct em_vec3 d = dir;
	em_vec3_normalize(&d);
	em_sampler_sample(b->o.bg_map, EM_FILTER_BILINEAR, d, 0.0, c);
	for (int k = 0; k < 3; k++)
		out[k] = (double)c[k];
}

/* ---- path tracing ---- */

/* The dimensions (qmc.h) each bounce draws, from the path's first even
 * dimension on: the 2D samples as pairs, and the light pick and the
 * roulette sharing one (one evaluation of the pair). */
enum { DIM_LIGHT = 0, DIM_BSDF = 2, DIM_PICK_ROULETTE = 4, PATH_DIMS = 6 };

/* (fmax is a library call here, twice per bounce: 1% of the bake) */
static double max3(const double a[3])
{
	double m = a[0] > a[1] ? a[0] : a[1];
	return m > a[2] ? m : a[2];
}

/* Next-event estimation from a diffuse point whose rays leave from o:
 * the closed form of the lights that have one, and one light sample:
 * for those lights their shadow, for the others their light weighted
 * against BSDF sampling by the power heuristic (light.h), or all of it
 * at the path's last point (`last`), where no BSDF ray follows to find
 * the light's other share. */
static void direct(const struct em_bake *b, const struct surf *s, struct em_vec3 o,
		   double u_pick, const double u[2], const double beta[3], bool last,
		   double L[3], uint64_t *rays)
{
	struct em_light_sample ls;
	if (!em_light_sample(b, o, s->n, s->ng, u_pick, u, &ls))
		return;
	for (int k = 0; k < 3; k++)
		L[k] += beta[k] * s->kd[k] * ls.closed_form[k] / EM_PI;
	if (!(ls.pdf > 0))
		return;
	/* from the offset origin, so that the shadow ray stops short of the
	 * light by an absolute margin, whatever the distance */
	struct em_vec3 wi = em_vec3_sub(ls.q, o);
	double dist = em_vec3_len(wi);
	if (!(dist > 2 * b->eps) || !isfinite(dist))
		return;
	wi = em_vec3_scale(wi, 1 / dist);
	/* none below the geometric surface: BSDF sampling ends there too, and
	 * MIS needs both strategies over the same directions */
	double cx = em_vec3_dot(s->n, wi);
	if (cx <= 0 || em_vec3_dot(s->ng, wi) <= 0)
		return;
	struct em_ray sh;
	em_vec3_to_float(o, sh.org);
	em_vec3_to_float(wi, sh.dir);
	sh.tnear = 0.0f;
	sh.tfar = (float)(dist - b->eps);
	(*rays)++;
	bool shadowed = em_scene_occluded(b->scene, &sh);
	double pl = ls.pdf, pb = last ? 0 : cx / EM_PI, f;
	if (ls.closed && shadowed)
		f = -cx / (EM_PI * pl); /* what the closed form counted, not there */
	else if (!ls.closed && !shadowed) /* f cos / pl times pl^2 / (pl^2 + pb^2) */
		f = cx * pl / (EM_PI * (pl * pl + pb * pb));
	else
		return;
	double ke[3];
	if (ls.ke)
		memcpy(ke, ls.ke, sizeof ke);
	else
		emission_of(b, ls.tri, ls.bary[0], ls.bary[1], ke);
	for (int k = 0; k < 3; k++)
		L[k] += beta[k] * s->kd[k] * ke[k] * f;
}

void em_shade_path(const struct em_bake *b, const struct em_ray *primary,
		   const struct em_hit *first, uint64_t key, uint32_t index,
		   uint32_t dim0, double L[3], uint64_t *rays)
{
	/* the seed changes every scrambling (qmc.c hashes the key) */
	key ^= b->o.seed * 0x9e3779b97f4a7c15u;
	struct em_qmc_point pt = em_qmc_prepare(key, index);
	uint32_t d = dim0 + (dim0 & 1); /* pairs start at even dimensions */
	double beta[3] = { 1, 1, 1 }, pdf_bsdf = 0;
	bool specular = true;
	/* the normals of the surface the ray left */
	struct em_vec3 n_from = em_vec3(0, 0, 0), ng_from = n_from;
	struct em_hit h = *first;
	struct em_vec3 org = em_vec3_from_float(primary->org);
	struct em_vec3 dir = em_vec3_from_float(primary->dir);
	em_vec3_unit(&dir);
	L[0] = L[1] = L[2] = 0;
	for (int depth = 0; depth <= b->o.max_bounces; depth++, d += PATH_DIMS) {
		if (isinf(h.t)) {
			double bg[3];
			em_shade_background(b, dir, bg);
			for (int k = 0; k < 3; k++)
				L[k] += beta[k] * bg[k];
			return;
		}
		struct surf s;
		em_shade_surface(b, org, dir, &h, &s);
		if (s.emits) {
			double w = 1;
			if (!specular) {
				/* this emitter could also have been a light sample */
				w = em_light_hit_weight(b, org, n_from, ng_from, h.tri, s.p, pdf_bsdf);
			}
			for (int k = 0; k < 3; k++)
				L[k] += beta[k] * s.ke[k] * w;
		}
		/* where the rays from here leave: off the surface, as the ray
		 * fields round it (the emitter-hit pdf is taken from here too) */
		float of[3];
		em_vec3_to_float(em_vec3_add(s.p, em_vec3_scale(s.ng, b->eps)), of);
		struct em_vec3 o = em_vec3_from_float(of), nd;
		double uq[2]; /* the light pick, the roulette */
		em_qmc_pair(&pt, d + DIM_PICK_ROULETTE, uq);
		if (s.mirror) {
			nd = em_vec3_sub(dir, em_vec3_scale(s.n, 2 * em_vec3_dot(s.n, dir)));
			for (int k = 0; k < 3; k++)
				beta[k] *= s.ks[k];
			specular = true;
		} else {
			if (max3(s.kd) <= 0)
				return;
			double ul[2], ub[2];
			if (b->nlights) {
				em_qmc_pair(&pt, d + DIM_LIGHT, ul);
				direct(b, &s, o, uq[0], ul, beta, depth == b->o.max_bounces, L, rays);
			}
			em_qmc_pair(&pt, d + DIM_BSDF, ub);
			nd = em_warp_cosine(s.n, ub);
			double cn = em_vec3_dot(s.n, nd);
			pdf_bsdf = (cn > 0 ? cn : 0) / EM_PI;
			if (em_vec3_dot(s.ng, nd) <= 0)
				return; /* below the geometric surface */
			for (int k = 0; k < 3; k++)
				beta[k] *= s.kd[k];
			specular = false;
			n_from = s.n;
			ng_from = s.ng;
		}
		if (depth + 1 > b->o.max_bounces)
			return;
		if (depth + 1 >= b->o.rr_depth) {
			/* Cycles' rule: roulette by the square root of the
			 * throughput (compensations included) goes on more
			 * often than by the throughput itself (Mitsuba's):
			 * measured on the lit room, less variance for the time */
			double q = sqrt(max3(beta));
			q = q < 1 ? q : 1;
			if (!(q > 0) || uq[1] >= q)
				return;
			for (int k = 0; k < 3; k++)
				beta[k] /= q;
		}
		org = o;
		dir = nd;
		(*rays)++;
		em_scene_intersect1(b->scene, o, nd, &h);
	}
}

