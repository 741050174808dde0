/* bake_impl.h: what bake.c (setup, the source) and shade.c (the
 * integrands) share. Private to src/scene/. */
#ifndef ENVMAP_BAKE_IMPL_H
#define ENVMAP_BAKE_IMPL_H

#include <math.h>
#include <stdatomic.h>
#include <stdbool.h>

#include "envmap/bake.h"
#include "envmap/scene.h"
#include "envmap/vec.h"
#include "light.h"

struct tex {
	struct em_image img; /* linear RGBA */
};

/* What tracing changes: apart, so that the source's context stays a
 * const em_bake (resample.h). */
struct bake_counters {
	_Atomic uint64_t rays, primary;
};

struct em_bake {
	struct em_bake_opts o; /* origin resolved */
	const struct em_mesh *m;
	struct em_scene *scene;
	struct tex **kd_tex, **ke_tex; /* per material, NULL when none */
	struct em_light *lights;       /* emissive triangles, ascending */
	double *light_cdf;             /* cumulative power (light.c picks by
					* it), ends at light_power */
	size_t nlights;
	double light_power, eps;
	struct bake_counters *count;
};

/* A surface at a hit: ng and n unit and facing the incoming ray; the
 * colours are RGB. */
struct surf {
	struct em_vec3 p, ng, n;
	double kd[3], ke[3], ks[3];
	bool mirror, emits;
};

/* Vertex i of m. */
static inline struct em_vec3 bake_vertex(const struct em_mesh *m, uint32_t i)
{
	return em_vec3_from_float(m->pos + 3 * (size_t)i);
}

/* Channel k of the factor a map_Ke texture is multiplied by: the
 * material's Ke, or 1 when that is black (the map alone). */
static inline double bake_ke_factor(const struct em_material *mat, int k)
{
	bool black = mat->ke[0] == 0 && mat->ke[1] == 0 && mat->ke[2] == 0;
	return black ? 1.0 : (double)mat->ke[k];
}

/* shade.c */
void em_shade_surface(const struct em_bake *b, struct em_vec3 org,
		      struct em_vec3 dir, const struct em_hit *h, struct surf *s);
void em_shade_background(const struct em_bake *b, struct em_vec3 dir,
			 double out[3]);
/* Path-traced radiance along a primary ray whose first hit is known,
 * with sample index of the sequence keyed by key (and the bake's seed),
 * dimensions dim0 and up (bake.h's em_bake_trace): from the first even
 * one on, six per bounce. */
void em_shade_path(const struct em_bake *b, const struct em_ray *primary,
		   const struct em_hit *first, uint64_t key, uint32_t index,
		   uint32_t dim0, double L[3], uint64_t *rays);

#endif
