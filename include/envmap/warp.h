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

/* sin and cos of x in [0, 2 pi] (the samplers' angles), a quarter of
 * libm's sincos' instructions: x less the nearest multiple k of pi/2 (pi/2
 * in two parts, so the remainder is exact to an ulp), Taylor series to
 * r^16 on |r| <= pi/4 (truncation under 1e-16), the quadrant k's
 * rotation. */
static inline void em_warp_sincos(double x, double *s, double *c)
{
	int k = (int)(x * (2 / EM_PI) + 0.5);
	double r = (x - k * 1.57079632673412561417) - k * 6.07710050650619224932e-11;
	double r2 = r * r;
	double sr = r + r * r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 +
		    r2 * (1.0 / 362880 + r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800 +
		    r2 * (-1.0 / 1307674368000)))))));
	double cr = 1 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 +
		    r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200 +
		    r2 * (1.0 / 20922789888000))))))));
	switch (k & 3) {
	case 0: *s = sr; *c = cr; break;
	case 1: *s = cr; *c = -sr; break;
	case 2: *s = -sr; *c = -cr; break;
	default: *s = -cr; *c = sr; break;
	}
}

/* atan2(y, x) for y >= 0 (an angle in [0, pi]: between two directions,
 * of a spherical triangle) within a few ulps of libm's, at a fraction of
 * its cost (the light sampler takes several per shading point): the
 * argument reduced to [0, 0.66], Moshier's rational approximation there
 * (Cephes' atan, peak error 2.6e-18), the octant folded back. 0 at 0, 0;
 * NaN for NaN. */
static inline double em_warp_atan2(double y, double x)
{
	double ax = fabs(x), mx = ax > y ? ax : y, mn = ax > y ? y : ax;
	if (!(mx > 0))
		return mx == mx ? 0 : mx; /* NaN stays NaN */
	double t = mn / mx, base = 0, u = t;
	if (t > 0.66) { /* atan t = pi/4 + atan((t - 1) / (t + 1)) */
		u = (t - 1) / (t + 1);
		base = 0.78539816339744830962;
	}
	double z = u * u;
	double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z -
		     7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z -
		   6.485021904942025371773e1;
	double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z +
		     4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z +
		   1.945506571482613964425e2;
	double r = base + (u + u * z * (p / q));
	if (y > ax)
		r = 1.57079632679489661923 - r;
	return x < 0 ? 3.14159265358979323846 - r : r;
}

/* A direction about unit n with density cos / pi for u uniform in
 * [0, 1)^2 (Malley's method: a uniform point of the unit disc, radius
 * sqrt(u[0]), lifted onto the hemisphere); u[0] alone sets the cosine,
 * sqrt(1 - u[0]). */
static inline struct em_vec3 em_warp_cosine(struct em_vec3 n, const double u[2])
{
	double r = sqrt(u[0]), sp, cp;
	em_warp_sincos(2 * EM_PI * u[1], &sp, &cp);
	struct em_vec3 t, b;
	em_warp_frame(n, &t, &b);
	return em_warp_to_world(t, b, n, r * cp, r * sp, sqrt(1 - u[0])); /* u[0] < 1 */
}

#endif
