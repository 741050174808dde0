/* test_light_cos.c: the cosine sampler of the light sampler
 * (src/scene/light_cos.c): its projected solid angle is Lambert's, its
 * directions lie in the triangle with density cos / psa, and it refuses
 * where it is ill-conditioned. */
#include "test_util.h"

#include "../src/scene/light.h"
#include "envmap/qmc.h"
#include "light_fixtures.h"

/* The cosine sampler (light_cos.c): its projected solid angle is
 * Lambert's, its directions lie in the triangle, and their density is n .
 * w / psa: the mean of w over 16384 of them (a net: measured within
 * 1e-4; uniform directions are 0.17 off) is the cosine-weighted mean
 * direction by the midpoint rule (1000^2 cells), with the pole inside
 * the triangle, outside it, and on an edge's great circle. */
static void light_cos_sample__pole_inside_and_out__cosine_density(void **state)
{
	(void)state;
	const struct em_vec3 cases[][2] = {
		{ { 0.3, 0.3, 0.05 }, { 0, 0, 1 } },     /* pole inside, 5 cm */
		{ { 0.3, 0.3, 0.3 }, { 0.3, -0.2, 1 } }, /* inside, tilted */
		{ { 1.2, 0.5, 0.02 }, { 0, 0, 1 } },     /* outside, near the plane */
		{ { -0.4, 0.3, 0.3 }, { 0.2, 0.1, 1 } }, /* outside */
		{ { 0.5, 0.5, 0.4 }, { -0.3, 0.1, 1 } }, /* beyond the hypotenuse */
		/* an edge's great circle through the pole (axis-aligned walls
		 * and lamps): it projects to a line through the disc's centre */
		{ { 1.3, 0, 0.3 }, { 0.3, 0, 1 } },
		{ { 0.25, 0.25, 0.02 }, { 0, 0, 1 } },   /* inside, by the hypotenuse */
	};
	int run = 0;
	for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
		struct em_vec3 p = cases[c][0], n = cases[c][1];
		em_vec3_unit(&n);
		n = em_vec3_scale(n, -1.0); /* the triangle is below every point */
		struct em_vec3 v[3];
		for (int k = 0; k < 3; k++) {
			v[k] = em_vec3_sub(tri[k], p);
			em_vec3_unit(&v[k]);
		}
		double want_psa = lambert(p, n, tri), psa = -1;
		/* the cosine-weighted mean direction, by the midpoint rule */
		struct em_vec3 want = em_vec3(0, 0, 0);
		enum { M = 1000 };
		for (int i = 0; i < M; i++)
			for (int j = 0; i + j < M; j++)
				for (int up = 0; up < 2 && i + j + up < M; up++) {
					double b1 = (i + (up ? 2.0 : 1.0) / 3) / M, b2 = (j + (up ? 2.0 : 1.0) / 3) / M;
					struct em_vec3 d = em_vec3_sub(bary_point(tri, b1, b2), p);
					double d2 = em_vec3_dot(d, d);
					em_vec3_unit(&d);
					double dw = fabs(d.z) / d2 * 0.5 / ((double)M * M); /* cos_l dA / d^2 */
					want = em_vec3_add(want, em_vec3_scale(d, em_vec3_dot(n, d) * dw));
				}
		want = em_vec3_scale(want, 1 / want_psa);
		struct em_vec3 mean = em_vec3(0, 0, 0);
		enum { COUNT = 16384 };
		int got = 0;
		for (uint32_t i = 0; i < COUNT; i++) {
			double u[2];
			em_qmc_2d(13 + c, i, 0, u);
			struct em_vec3 w;
			if (!em_light_cos_sample(v, n, u, &w, &psa))
				continue;
			got++;
			assert_near(em_vec3_dot(w, w), 1, 1e-12);
			for (int k = 0; k < 3; k++) /* inside every edge's plane */
				assert_true(em_vec3_dot(w, em_vec3_cross(v[k], v[(k + 1) % 3])) *
						    em_vec3_dot(v[(k + 2) % 3],
								em_vec3_cross(v[k], v[(k + 1) % 3])) >= -1e-12);
			mean = em_vec3_add(mean, em_vec3_scale(w, 1.0 / COUNT));
		}
		if (got == 0)
			continue;
		run++;
		assert_int_equal(got, COUNT);
		if (!(fabs(psa - want_psa) <= 1e-10 * want_psa))
			fail_msg("case %zu: psa %.15g, Lambert %.15g", c, psa, want_psa);
		double err = em_vec3_len(em_vec3_sub(mean, want));
		if (!(err <= 2e-4))
			fail_msg("case %zu: mean direction %g %g %g, want %g %g %g", c, mean.x, mean.y,
				 mean.z, want.x, want.y, want.z);
	}
	assert_int_equal(run, 7);
}

/* Where the cosine sampler is ill-conditioned it says so (and the light
 * sampler falls back to the warp): a vertex within 1e-6 of the pole (a
 * review found psa up to 75% off there), a psa under 1e-8; and where it
 * answers near such places, its psa is Lambert's. */
static void light_cos_sample__by_the_pole_or_tiny__refused_or_right(void **state)
{
	(void)state;
	struct em_vec3 n = em_vec3(0, 0, 1), w;
	double u[2] = { 0.4, 0.6 }, psa;
	for (int e = 3; e <= 12; e++) {
		double eps = pow(10, -e);
		struct em_vec3 v[3] = { { eps, 0, 1 }, { 0.5, 0.2, 0.6 }, { -0.1, 0.7, 0.5 } };
		for (int k = 0; k < 3; k++)
			em_vec3_unit(&v[k]);
		bool ok = em_light_cos_sample(v, n, u, &w, &psa);
		if (eps < 1e-6)
			assert_false(ok);
		if (ok) { /* Lambert's formula for the directions from the origin */
			double want = lambert(em_vec3(0, 0, 0), n, v);
			if (!(fabs(psa - want) <= 1e-9 * want))
				fail_msg("vertex %g from the pole: psa %.15g, Lambert %.15g", eps, psa, want);
		}
	}
	struct em_vec3 tiny[3] = { { 0.3, 0.2, 0.9 }, { 0.3 + 1e-6, 0.2, 0.9 }, { 0.3, 0.2 + 1e-6, 0.9 } };
	for (int k = 0; k < 3; k++)
		em_vec3_unit(&tiny[k]);
	assert_false(em_light_cos_sample(tiny, n, u, &w, &psa));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(light_cos_sample__pole_inside_and_out__cosine_density),
		cmocka_unit_test(light_cos_sample__by_the_pole_or_tiny__refused_or_right),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
