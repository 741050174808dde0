/* light_fixtures.h: what test_light.c and test_light_cos.c share: a
 * triangle, its points by barycentrics, and Lambert's formula for the
 * irradiance it gives (the independent reference of both). */
#ifndef ENVMAP_TEST_LIGHT_FIXTURES_H
#define ENVMAP_TEST_LIGHT_FIXTURES_H

#include <math.h>
#include <stdint.h>

#include "envmap/vec.h"

/* A 1 x 1 right triangle in the plane z = 0 (any winding: emission is
 * two-sided). */
static const struct em_vec3 tri[3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } };

static inline struct em_vec3 bary_point(const struct em_vec3 v[3], double b1, double b2)
{
	return em_vec3(v[0].x * (1 - b1 - b2) + v[1].x * b1 + v[2].x * b2,
		       v[0].y * (1 - b1 - b2) + v[1].y * b1 + v[2].y * b2,
		       v[0].z * (1 - b1 - b2) + v[1].z * b1 + v[2].z * b2);
}

/* Irradiance at p (normal n) from the triangle at radiance 1: Lambert's
 * formula for a polygon, E = 1/2 sum over edges of the angle the edge
 * subtends times n . (the unit normal of its plane through p). */
static inline double lambert(struct em_vec3 p, struct em_vec3 n, const struct em_vec3 v[3])
{
	double e = 0;
	for (int i = 0; i < 3; i++) {
		struct em_vec3 a = em_vec3_sub(v[i], p), b = em_vec3_sub(v[(i + 1) % 3], p);
		em_vec3_unit(&a);
		em_vec3_unit(&b);
		struct em_vec3 g = em_vec3_cross(a, b);
		double theta = atan2(em_vec3_len(g), em_vec3_dot(a, b));
		em_vec3_unit(&g);
		e += theta * em_vec3_dot(n, g);
	}
	return fabs(e) / 2;
}

/* The next of a 64-bit LCG's numbers at *z, in [0, 1) (53 bits). */
static inline double lcg01(uint64_t *z)
{
	*z = *z * 6364136223846793005u + 1442695040888963407u;
	return (double)(*z >> 11) * 0x1p-53;
}

#endif
