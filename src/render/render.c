/* render.c: the object (the analytic unit ball, or a mesh through the
 * ray tracer), the camera's rays and the pixel loop. A mirror pixel's
 * footprint is the solid angle between the reflections of its own ray
 * and of the rays one pixel right and one down (ray differentials, taken
 * by tracing the neighbours: the ball's curvature and a mesh's shading
 * normals alike), so a small ball reads the map's coarse levels. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "render_def.h"

/* A surface point of the object (unit-ball frame). */
struct surf {
	bool hit;
	struct em_vec3 p, n, refl; /* n: unit, facing the ray */
	struct em_vec3 wo;         /* towards the viewer: -ray */
};

/* A row's buffers (a thread's, kept across calls in its slot). */
struct em_render_row {
	struct em_vec3 *org, *dir; /* the row's rays, its neighbours' */
	struct surf *s;
	struct em_ray *rays;       /* meshes only */
	struct em_hit *hits;
	struct em_render_tap *tap; /* one per pixel */
	double *rgba;
	int *alt;                  /* a neighbour's slot, or its opposite's */
	struct em_vec3 *td;        /* the taps of one sampler, gathered */
	float *tfp, *trgba;
	int *ti;
};

static void row_free(struct em_render_row *b)
{
	free(b->org);
	free(b->s);
	free(b->rays);
	free(b->hits);
	free(b->tap);
	free(b->rgba);
	free(b->alt);
	free(b->td);
	free(b->tfp);
	free(b->trgba);
	free(b->ti);
}

static bool row_alloc(struct em_render_row *b, int w, int k, bool mesh)
{
	size_t n = (size_t)w * (size_t)k;
	memset(b, 0, sizeof *b);
	b->org = malloc(2 * n * sizeof *b->org);
	b->s = malloc(n * sizeof *b->s);
	b->rays = mesh ? malloc(n * sizeof *b->rays) : NULL;
	b->hits = mesh ? malloc(n * sizeof *b->hits) : NULL;
	b->tap = malloc((size_t)w * sizeof *b->tap);
	b->rgba = malloc(4 * (size_t)w * sizeof *b->rgba);
	b->alt = malloc(n * sizeof *b->alt);
	b->td = malloc((size_t)w * sizeof *b->td);
	b->tfp = malloc((size_t)w * sizeof *b->tfp);
	b->trgba = malloc(4 * (size_t)w * sizeof *b->trgba);
	b->ti = malloc((size_t)w * sizeof *b->ti);
	b->dir = b->org ? b->org + n : NULL;
	if (!b->org || !b->s || (mesh && (!b->rays || !b->hits)) || !b->tap || !b->rgba ||
	    !b->alt || !b->td || !b->tfp || !b->trgba || !b->ti) {
		row_free(b);
		return false;
	}
	return true;
}

void em_render_opts_init(struct em_render_opts *o)
{
	struct em_camera c;
	memset(o, 0, sizeof *o);
	em_camera_init(&c);
	em_view_init(&o->view, &c, 512, 512);
	em_mat_parse("mirror", &o->mat);
	o->scale = 1.0f;
	o->radius = 1.0;
	o->spp = 64;
	o->seed = 1;
}

/* The mesh moved into the unit ball (its bounds' centre to the origin,
 * its farthest vertex at distance 1), as a BVH. */
static enum em_err build_mesh(struct em_render *r, const struct em_mesh *m)
{
	if (m->ntris == 0)
		return EM_ERR_INVALID;
	struct em_vec3 c = em_vec3_scale(em_vec3_add(em_vec3_from_float(m->bmin),
						     em_vec3_from_float(m->bmax)), 0.5);
	double far2 = 0.0;
	for (size_t i = 0; i < 3 * m->ntris; i++) {
		struct em_vec3 d = em_vec3_sub(em_vec3_from_float(m->pos + 3 * (size_t)m->tri[i]), c);
		far2 = fmax(far2, em_vec3_dot(d, d));
	}
	if (!(far2 > 0.0))
		return EM_ERR_INVALID;
	struct em_mesh moved = *m;
	float *pos = malloc(m->nverts * 3 * sizeof *pos);
	if (!pos)
		return EM_ERR_NOMEM;
	r->mesh_centre = c;
	r->mesh_scale = 1.0 / sqrt(far2);
	for (size_t v = 0; v < m->nverts; v++) {
		struct em_vec3 p = em_vec3_from_float(m->pos + 3 * v);
		em_vec3_to_float(em_vec3_scale(em_vec3_sub(p, c), r->mesh_scale), pos + 3 * v);
	}
	moved.pos = pos;
	char detail[160];
	enum em_err e = em_scene_build(&r->bvh, &moved, detail, sizeof detail);
	free(pos);
	r->mesh = m;
	return e;
}

static enum em_err create(struct em_render **out, const struct em_render_opts *o,
			  const struct em_sampler *map, const struct em_mesh *mesh,
			  const struct em_bake *scene, struct em_render_base *shared)
{
	*out = NULL;
	if ((o->light == EM_LIGHT_SCENE) ? !scene : !map)
		return EM_ERR_INVALID;
	if (o->spp < 1 || !(o->radius > 0.0) || !isfinite(o->radius) ||
	    o->view.width < 1 || o->view.height < 1)
		return EM_ERR_RANGE;
	struct em_render *r = calloc(1, sizeof *r);
	if (!r)
		return EM_ERR_NOMEM;
	r->o = *o;
	r->nslots = omp_get_max_threads();
	r->slots = calloc((size_t)r->nslots, sizeof *r->slots);
	r->map = map;
	r->shared = shared;
	r->scene = scene;
	enum em_err e = !r->slots ? EM_ERR_NOMEM : mesh ? build_mesh(r, mesh) : EM_OK;
	if (e == EM_OK && o->light == EM_LIGHT_MAP)
		e = em_render_shade_init(r);
	if (e != EM_OK) {
		em_render_free(r);
		return e;
	}
	*out = r;
	return EM_OK;
}

enum em_err em_render_create(struct em_render **out, const struct em_render_opts *o,
			     const struct em_sampler *map, const struct em_mesh *mesh,
			     const struct em_bake *scene)
{
	return create(out, o, map, mesh, scene, NULL);
}

enum em_err em_render_create_shared(struct em_render **out, const struct em_render_opts *o,
				    const struct em_sampler *map,
				    struct em_render_base *shared)
{
	return create(out, o, map, NULL, NULL, shared);
}

void em_render_free(struct em_render *r)
{
	if (!r)
		return;
	em_render_shade_release(r);
	em_scene_free(r->bvh);
	for (int t = 0; t < r->nslots; t++)
		row_free(&r->slots[t]);
	free(r->slots);
	free(r);
}

static void sphere_hit(struct em_vec3 o, struct em_vec3 d, struct surf *s)
{
	double b = em_vec3_dot(o, d), c = em_vec3_dot(o, o) - 1.0, disc = b * b - c;
	s->hit = disc >= 0.0;
	if (!s->hit)
		return;
	s->p = em_vec3_add(o, em_vec3_scale(d, -b - sqrt(disc)));
	s->n = s->p;
	em_vec3_normalize(&s->n);
}

/* The mesh's shading normal at a hit (the interpolated vertex normals,
 * else the geometric one), facing the ray. */
static void mesh_normal(const struct em_render *r, const struct em_hit *h,
			struct em_vec3 d, struct em_vec3 *n)
{
	const struct em_mesh *m = r->mesh;
	struct em_vec3 ng = em_vec3_from_float(h->ng);
	if (em_vec3_dot(ng, d) > 0.0)
		ng = em_vec3_scale(ng, -1.0);
	em_vec3_normalize(&ng);
	*n = ng;
	if (!m->tri_nrm)
		return;
	const uint32_t *k = m->tri_nrm + 3 * (size_t)h->tri;
	if (k[0] == EM_OBJ_NONE || k[1] == EM_OBJ_NONE || k[2] == EM_OBJ_NONE)
		return;
	double w[3] = { 1.0 - (double)h->u - (double)h->v, (double)h->u, (double)h->v };
	struct em_vec3 s = em_vec3(0, 0, 0);
	for (int i = 0; i < 3; i++)
		s = em_vec3_add(s, em_vec3_scale(em_vec3_from_float(m->nrm + 3 * (size_t)k[i]), w[i]));
	if (!em_vec3_normalize(&s))
		return;
	*n = em_vec3_dot(s, ng) < 0.0 ? em_vec3_scale(s, -1.0) : s;
}

/* The object along n rays. */
static void trace(const struct em_render *r, int n, const struct em_vec3 *org,
		  const struct em_vec3 *dir, struct surf *s, struct em_ray *rays,
		  struct em_hit *hits)
{
	if (!r->bvh) {
		for (int i = 0; i < n; i++)
			sphere_hit(org[i], dir[i], &s[i]);
	} else {
		for (int i = 0; i < n; i++) {
			em_vec3_to_float(org[i], rays[i].org);
			em_vec3_to_float(dir[i], rays[i].dir);
			rays[i].tnear = 0.0f;
			rays[i].tfar = INFINITY;
		}
		em_scene_intersect(r->bvh, n, rays, hits, true);
		for (int i = 0; i < n; i++) {
			s[i].hit = isfinite(hits[i].t);
			if (!s[i].hit)
				continue;
			s[i].p = em_vec3_add(org[i], em_vec3_scale(dir[i], (double)hits[i].t));
			mesh_normal(r, &hits[i], dir[i], &s[i].n);
		}
	}
	for (int i = 0; i < n; i++) {
		s[i].wo = em_vec3_scale(dir[i], -1.0);
		if (s[i].hit && !em_vec3_reflect(dir[i], s[i].n, &s[i].refl))
			s[i].hit = false;
	}
}

/* The solid angle of the reflected cone: the parallelogram between the
 * reflections of the neighbours' rays, one pixel apart in x and in y. */
static double footprint(const struct surf *c, const struct surf *dx, const struct surf *dy)
{
	if (!dx->hit || !dy->hit)
		return 4.0 * EM_PI;
	struct em_vec3 a = em_vec3_sub(dx->refl, c->refl), b = em_vec3_sub(dy->refl, c->refl);
	double fp = em_vec3_len(em_vec3_cross(a, b));
	return fmin(fp, 4.0 * EM_PI);
}

/* The background along primary ray direction d (pixel solid angle pix):
 * a tap of the map, or rgba directly (none, a colour, the scene). */
static void background(const struct em_render *r, struct em_vec3 d, double pix,
		       uint64_t key, struct em_render_tap *tap, double rgba[4])
{
	rgba[3] = r->o.bg == EM_BG_NONE ? 0.0 : 1.0;
	if (r->o.bg != EM_BG_MAP) {
		for (int c = 0; c < 3; c++)
			rgba[c] = r->o.bg == EM_BG_COLOR ? (double)r->o.bg_rgb[c] : 0.0;
	} else if (r->o.light == EM_LIGHT_SCENE) {
		struct em_vec3 o = r->o.origin;
		if (!r->o.view.ortho)
			o = em_vec3_add(o, em_vec3_scale(r->o.view.eye, r->o.radius));
		em_bake_trace(r->scene, o, d, key, 0, 0, rgba);
	} else {
		*tap = (struct em_render_tap){ r->map, EM_FILTER_AREA, d, (float)pix, { 1, 1, 1 } };
	}
}

static void scene_radiance(const void *ctx, struct em_vec3 org, struct em_vec3 dir,
			   uint64_t key, uint32_t index, uint32_t dim0, double L[3])
{
	em_bake_trace(ctx, org, dir, key, index, dim0, L);
}

/* The object's shading at s: a tap of the environment-mapped materials,
 * or the Monte Carlo's rgb directly. */
static void shade(const struct em_render *r, const struct surf *s, double fp, uint64_t key,
		  struct em_render_tap *tap, double rgb[3])
{
	struct em_vec3 p = em_vec3_add(r->o.origin, em_vec3_scale(s->p, r->o.radius));
	if (r->o.light == EM_LIGHT_MAP)
		em_render_shade_map(r, p, s->n, s->wo, s->refl, fp, tap);
	else if (r->o.light == EM_LIGHT_REFERENCE)
		/* a mirror's one ray reads a map, which draws no samples:
		 * more than one lookup would be the same value again */
		em_truth_shade(&r->o.mat, em_render_map_radiance, r, p, s->n, s->wo, key, 0,
			       r->o.mat.kind == EM_MAT_MIRROR ? 1 : (uint32_t)r->o.spp, 0, rgb);
	else
		em_truth_shade(&r->o.mat, scene_radiance, r->scene, p, s->n, s->wo, key, 0,
			       (uint32_t)r->o.spp, 0, rgb);
}

/* The row's taps, a sampler and filter at a time, into rgba. */
static void read_taps(struct em_render_row *b, int w)
{
	for (int x0 = 0; x0 < w; x0++) {
		const struct em_sampler *s = b->tap[x0].s;
		enum em_filter f = b->tap[x0].f;
		if (!s)
			continue;
		int n = 0;
		for (int x = x0; x < w; x++)
			if (b->tap[x].s == s && b->tap[x].f == f) {
				b->td[n] = b->tap[x].d;
				b->tfp[n] = b->tap[x].fp;
				b->ti[n++] = x;
			}
		em_sampler_sample_n(s, f, n, b->td, b->tfp, b->trgba, NULL);
		for (int i = 0; i < n; i++) {
			struct em_render_tap *t = &b->tap[b->ti[i]];
			for (int c = 0; c < 3; c++)
				b->rgba[4 * b->ti[i] + c] = (double)b->trgba[4 * i + c] * t->k[c];
			t->s = NULL;
		}
	}
}

/* Whether the shading reads the map over a footprint (mirror, polished
 * GGX): then the neighbours' rays are traced too. */
static bool needs_footprint(const struct em_render *r)
{
	return r->o.light == EM_LIGHT_MAP && !r->level && r->o.mat.kind != EM_MAT_LAMBERT;
}

/* Row y into px (b: the thread's buffers): each pixel's ray and, for a
 * footprint, its neighbours' right and down (at the silhouette, where
 * one misses, left or up instead). The right neighbour is the next
 * pixel's own ray and the one down the next row's: traced once, 2 w + 1
 * rays where 3 w were (the same coordinates, exact in doubles). */
static void render_row(const struct em_render *r, int y, struct em_render_row *bp, float *px)
{
	const struct em_view *v = &r->o.view;
	int w = v->width;
	bool nb = needs_footprint(r);
	struct em_render_row b = *bp;
	/* slots 0 .. w - 1: the row's own rays; with neighbours, w: right
	 * of the last pixel, w + 1 + x: below pixel x */
	int n = nb ? 2 * w + 1 : w;
	for (int i = 0; i < n; i++) {
		int x = i <= w ? i : i - w - 1;
		em_view_ray(v, x + 0.5, y + 0.5 + (i > w), &b.org[i], &b.dir[i]);
	}
	trace(r, n, b.org, b.dir, b.s, b.rays, b.hits);
	/* where a neighbour misses (the silhouette), the one on the other
	 * side, traced after the rest into the spare slots from n on */
	int m = n;
	for (int x = 0; nb && x < w; x++)
		for (int k = 1; k <= 2; k++) {
			int i = k == 1 ? x + 1 : w + 1 + x;
			b.alt[2 * x + k - 1] = i;
			if (b.s[x].hit && !b.s[i].hit) {
				em_view_ray(v, x + 0.5 - (k == 1), y + 0.5 - (k == 2), &b.org[m],
					    &b.dir[m]);
				b.alt[2 * x + k - 1] = m++;
			}
		}
	if (m > n)
		trace(r, m - n, b.org + n, b.dir + n, b.s + n, b.rays ? b.rays + n : NULL,
		      b.hits ? b.hits + n : NULL);
	/* a pixel's solid angle on the axis (ortho's backdrop too: half
	 * height 1, the 90-degree pinhole) */
	double pix = (2.0 * v->half_h / v->height) * (2.0 * v->half_h / v->height);
	for (int x = 0; x < w; x++) {
		const struct surf *c = &b.s[x];
		uint64_t key = r->o.seed * 0x9e3779b97f4a7c15u ^ ((uint64_t)y * (uint64_t)w + (uint64_t)x);
		double *rgba = b.rgba + 4 * x;
		rgba[0] = rgba[1] = rgba[2] = 0.0;
		rgba[3] = 1.0;
		b.tap[x].s = NULL;
		if (c->hit) {
			double fp = 0.0;
			if (nb)
				fp = footprint(c, &b.s[b.alt[2 * x]], &b.s[b.alt[2 * x + 1]]);
			shade(r, c, fp, key, &b.tap[x], rgba);
		} else {
			struct em_vec3 d = b.dir[x];
			if (v->ortho) { /* the 90-degree pinhole's direction */
				d = em_vec3_add(em_vec3_sub(b.org[x], v->eye), v->fwd);
				em_vec3_normalize(&d);
			}
			double cf = fabs(em_vec3_dot(d, v->fwd));
			background(r, d, pix * cf * cf * cf, key, &b.tap[x], rgba);
		}
	}
	read_taps(&b, w);
	for (int x = 0; x < 4 * w; x++)
		px[x] = (float)(b.rgba[x] * (x % 4 == 3 ? 1.0 : (double)r->o.scale));
}

enum em_err em_render_rows(struct em_render *r, int y0, int n, float *buf)
{
	const struct em_view *v = &r->o.view;
	if (y0 < 0 || n < 0 || y0 + n > v->height)
		return EM_ERR_RANGE;
	int fail = 0;
	#pragma omp parallel
	{
		/* a thread's row buffers live in its slot from one band to the
		 * next: a megabyte a row would be fresh pages (glibc maps
		 * blocks that large) to zero every band */
		int t = omp_get_thread_num();
		struct em_render_row own = { 0 }, *b = t < r->nslots ? &r->slots[t] : &own;
		/* 2 w + 1 rays and room for 2 more a pixel (the
		 * silhouette's): 5 a pixel hold them */
		bool ok = b->s || row_alloc(b, v->width, needs_footprint(r) ? 5 : 1, r->bvh != NULL);
		if (!ok) {
			#pragma omp atomic write
			fail = 1;
		}
		#pragma omp for schedule(dynamic, 1)
		for (int y = y0; y < y0 + n; y++)
			if (ok)
				render_row(r, y, b, buf + (size_t)4 * (size_t)v->width * (size_t)(y - y0));
		row_free(&own);
	}
	return fail ? EM_ERR_NOMEM : EM_OK;
}

enum em_err em_render_image(struct em_render *r, struct em_image *out)
{
	const struct em_view *v = &r->o.view;
	enum em_err e = em_image_init(out, v->width, v->height, EM_IMAGE_MAX_TEXELS);
	if (e == EM_OK)
		e = em_render_rows(r, 0, v->height, out->px);
	if (e != EM_OK)
		em_image_release(out);
	return e;
}
