/* light.h: next-event estimation's light sampler: an emissive triangle
 * picked by power, a point on it by solid angle (Arvo's spherical
 * triangle sampling) when it is seen large, by area when small; and the
 * pdf of any emitter point, so that a BSDF-sampled ray that hits an
 * emitter weighs itself (MIS) against exactly the density the sampler
 * has there. Every pdf is per unit solid angle at the shading point;
 * near a triangle it follows the cosine at that point too (pbrt-v4's
 * warp product sampling).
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
 * the normal), its centroid, |n|^2 and the longest edge squared. */
struct em_light_tri {
	struct em_vec3 v[3], e1, e2, n, centre;
	double nn, l2max;
};

/* t's data for the vertices v. */
void em_light_tri_prepare(const struct em_vec3 v[3], struct em_light_tri *t);

/* A bake's emitter: the triangle's index, its data, and whether its
 * emission is the same all over it (no map_Ke), ke. */
struct em_light {
	uint32_t tri;
	bool uniform;
	double ke[3];
	struct em_light_tri g;
};

/* A point on triangle v seen from p, for u uniform in [0,1)^2: its
 * barycentric coordinates of v[1] and v[2] in bary, and the pdf of its
 * direction from p; false (nothing set) when p sees no area of it. n is
 * the unit normal at p: by direction, the density also follows the
 * cosine to n (roughly: bilinear between the vertices' cosines, floored
 * at 0.01); a zero n samples the solid angle uniformly. */
bool em_light_tri_sample(struct em_vec3 p, struct em_vec3 n, const struct em_light_tri *v,
			 const double u[2], double bary[2], double *pdf);
/* The pdf em_light_tri_sample has for point q of triangle v seen from p
 * with normal n (0 when it cannot give q). */
double em_light_tri_pdf(struct em_vec3 p, struct em_vec3 n, const struct em_light_tri *v,
			struct em_vec3 q);

/* The projected solid angle of triangle v at p, the integral over it of
 * n . w dw, when p is near it (nearer its plane than its longest edge)
 * and sees it wholly above the planes of its unit normals n and ng (ng
 * zero: n's only); otherwise 0. */
double em_light_tri_psa(struct em_vec3 p, struct em_vec3 n, struct em_vec3 ng,
			const struct em_light_tri *v);

/* A direction w over the spherical triangle of unit directions v (all
 * above n's plane) with density exactly n . w / psa, psa its projected
 * solid angle (set too), for u uniform in [0, 1)^2 (light_cos.c); false
 * when it is ill-conditioned: a vertex within 1e-6 of the pole n, an
 * edge's great circle through it (within 1e-9), a psa under 1e-8. The
 * caller checks psa against Lambert's formula too. */
bool em_light_cos_sample(const struct em_vec3 v[3], struct em_vec3 n, const double u[2],
			 struct em_vec3 *w, double *psa);

/* A light sample, and the closed form of the lights that have one.
 *
 * Where a light is near (as em_light_tri_psa asks, and within
 * EM_LIGHT_CLOSED_REACH longest edges of its centre), wholly above the
 * shading point's horizon and emits the same
 * all over, its unshadowed irradiance is known exactly: its projected
 * solid angle times its radiance. With at most EM_LIGHT_CLOSED_MAX
 * lights, closed_form sums that over all such lights, and the sample only
 * estimates their shadows, as a control variate: minus cos / pdf when a
 * sample of such a light (`closed`) is occluded, nothing when not. So
 * next to a lamp nothing shadows, the estimate is exact where uniform
 * solid-angle sampling is noisiest (a ceiling 2 cm above it, seen at
 * grazing angles). A sample of any other light is the usual cos / pdf,
 * weighted against BSDF sampling. */
#define EM_LIGHT_CLOSED_MAX 8
/* Farther, a light gets the usual estimate: seen small, it is little of
 * the noise, and its closed form would cost as much as a large one's. On
 * the lit room, reach 2 took 12% off the bake's time with the MSE the
 * same (to 2e-4, relative); reach 1.4 as well, 0.5 lost half the gain. */
#define EM_LIGHT_CLOSED_REACH 2
/* The projected solid angle from which a closed light's shadow samples
 * follow the cosine exactly (light_cos.c), not roughly (the warp): the
 * exact ones cost a Newton search, and a light seen smaller gives little
 * to its shadows. On the lit room, 0.01 cost 3% of the bake's time, 0.003
 * 7%, 0.001 13%; from 0.003 on the half-shadowed floor of bake.sh has no
 * texel below 0 (0.01: -6e-4 in its far shadow). */
#define EM_LIGHT_EXACT_PSA 0.003
struct em_light_sample {
	uint32_t tri;          /* the emissive triangle */
	double bary[2];        /* the point's barycentric u, v on it */
	struct em_vec3 q;      /* the point */
	double pdf;            /* the pick's probability times the point's pdf;
				* 0: no point, only closed_form */
	bool closed;           /* tri's light is in closed_form */
	const double *ke;      /* tri's emission when the same all over it,
				* else NULL (map_Ke: look it up at bary) */
	double closed_form[3]; /* sum of projected solid angle times Ke */
};

/* An emitter point of b seen from p with unit shading normal n (as in
 * em_light_tri_sample) and geometric normal ng: u_pick picks the
 * triangle, u the point (uniform in [0, 1)). False when b has no lights,
 * or when p sees no area of the one picked and no light has a closed
 * form. */
bool em_light_sample(const struct em_bake *b, struct em_vec3 p, struct em_vec3 n,
		     struct em_vec3 ng, double u_pick, const double u[2],
		     struct em_light_sample *s);
/* The pdf em_light_sample has for point q of emissive triangle tri seen
 * from p with normal n, for a light not in closed form there (MIS never
 * asks for those: their hits weigh 0); 0 for a triangle it never picks. */
double em_light_pdf(const struct em_bake *b, struct em_vec3 p, struct em_vec3 n, uint32_t tri,
		    struct em_vec3 q);
/* The MIS weight of a BSDF-sampled ray from p (normals n, ng; its
 * direction's pdf pdf_bsdf) that hits point q of emissive triangle tri:
 * the power heuristic against em_light_sample's pdf there, 0 where
 * em_light_sample's closed form counts all of the light, 1 for a triangle
 * em_light_sample never picks. */
double em_light_hit_weight(const struct em_bake *b, struct em_vec3 p, struct em_vec3 n,
			   struct em_vec3 ng, uint32_t tri, struct em_vec3 q, double pdf_bsdf);

#endif
