/* warp.h: the one tangent frame and the one cosine-weighted hemisphere
 * sampler (static inline, header only), shared by the prefilter, the path
 * tracer and the reference shading. */
#ifndef ENVMAP_WARP_H
#define ENVMAP_WARP_H

#include <math.h>

#include "envmap/vec.h"

/* t, b with t, b, n right-handed and orthonormal about unit n: Duff et
 * al. 2017, "Building an Orthonormal Basis, Revisited" (JCGT 6(1)):
 * branchless, continuous except across n.z = 0's sign flip, and accurate
 * near both poles (Frisvad's version is not near -z). */
static inline void em_warp_frame(struct em_vec3 n, struct em_vec3 *t, struct em_vec3 *b)
{
	double s = copysign(1.0, n.z), a = -1.0 / (s + n.z), k = n.x * n.y * a;
	*t = em_vec3(1.0 + s * n.x * n.x * a, s * k, -s * n.x);
	*b = em_vec3(k, s + n.y * n.y * a, -n.y);
}

/* Tangent-space direction x t + y b + z n. */
static inline struct em_vec3 em_warp_to_world(struct em_vec3 t, struct em_vec3 b,
					      struct em_vec3 n, double x, double y, double z)
{
	return em_vec3(t.x * x + b.x * y + n.x * z, t.y * x + b.y * y + n.y * z,
		       t.z * x + b.z * y + n.z * z);
}

/* A direction about unit n with density cos / pi for u uniform in
 * [0, 1)^2 (Malley's method: a uniform point of the unit disc, radius
 * sqrt(u[0]), lifted onto the hemisphere); u[0] alone sets the cosine,
 * sqrt(1 - u[0]). */
static inline struct em_vec3 em_warp_cosine(struct em_vec3 n, const double u[2])
{
	double r = sqrt(u[0]), ph = 2 * EM_PI * u[1];
	struct em_vec3 t, b;
	em_warp_frame(n, &t, &b);
	return em_warp_to_world(t, b, n, r * cos(ph), r * sin(ph), sqrt(fmax(0.0, 1 - u[0])));
}

#endif
