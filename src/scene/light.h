/* light.h: next-event estimation's light sampler: an emissive triangle
 * picked by power, a point on it by solid angle (Arvo's spherical
 * triangle sampling) when it is seen large, by area when small; and the
 * pdf of any emitter point, so that a BSDF-sampled ray that hits an
 * emitter weighs itself (MIS) against exactly the density the sampler
 * has there. Every pdf is per unit solid angle at the shading point.
 * Private to src/scene/. */
#ifndef ENVMAP_LIGHT_H
#define ENVMAP_LIGHT_H

#include <stdbool.h>
#include <stdint.h>

#include "envmap/vec.h"

struct em_bake;

/* Solid angles between which a triangle is sampled by direction (pbrt-v4's
 * bounds): below, Arvo's construction loses precision and 1/d^2 varies
 * little over the triangle anyway; above, the triangle nearly surrounds
 * the point and its spherical angles degenerate. */
#define EM_LIGHT_SPHERICAL_MIN 3e-4
#define EM_LIGHT_SPHERICAL_MAX 6.22

/* What the sampler needs of a triangle, computed once per emitter: its
 * vertices, edges from v[0], their cross product n (twice the area along
 * the normal), |n|^2 and the longest edge squared. */
struct em_light_tri {
	struct em_vec3 v[3], e1, e2, n;
	double nn, l2max;
};

/* t's data for the vertices v. */
void em_light_tri_prepare(const struct em_vec3 v[3], struct em_light_tri *t);

/* A bake's emitter: the triangle's index and its data. */
struct em_light {
	uint32_t tri;
	struct em_light_tri g;
};

/* A point on triangle v seen from p, for u uniform in [0,1)^2: its
 * barycentric coordinates of v[1] and v[2] in bary, and the pdf of its
 * direction from p; false (nothing set) when p sees no area of it. */
bool em_light_tri_sample(struct em_vec3 p, const struct em_light_tri *v, const double u[2],
			 double bary[2], double *pdf);
/* The pdf em_light_tri_sample has for point q of triangle v seen from p
 * (0 when it cannot give q). */
double em_light_tri_pdf(struct em_vec3 p, const struct em_light_tri *v, struct em_vec3 q);

struct em_light_sample {
	uint32_t tri;     /* the emissive triangle */
	double bary[2];   /* the point's barycentric u, v on it */
	struct em_vec3 q; /* the point */
	double pdf;       /* the pick's probability times the point's pdf */
};

/* An emitter point of b seen from p: u_pick picks the triangle, u the
 * point (uniform in [0, 1)). False when b has no lights or p sees no
 * area of the one picked. */
bool em_light_sample(const struct em_bake *b, struct em_vec3 p, double u_pick,
		     const double u[2], struct em_light_sample *s);
/* The pdf em_light_sample has for point q of emissive triangle tri seen
 * from p; 0 for a triangle it never picks. */
double em_light_pdf(const struct em_bake *b, struct em_vec3 p, uint32_t tri, struct em_vec3 q);

#endif
