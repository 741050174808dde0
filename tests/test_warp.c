/* test_warp.c: warp.h, the samplers' shared math: the tangent frame is
 * orthonormal and right-handed, the cosine sampler has the moments of
 * cos / pi, and sincos and atan2 agree with libm's to a few ulps. */
#include "test_util.h"

#include "envmap/qmc.h"
#include "envmap/warp.h"

/* warp.h: the frame is orthonormal and right-handed at the poles, on
 * the equator and between; cosine-weighted directions about n have the
 * moments of the density cos / pi: E[cos] = 2/3, E[cos^2] = 1/2, and
 * their mean direction is 2/3 n. */
static void warp__frame_and_cosine_sampler__orthonormal_with_cosine_moments(void **state)
{
	(void)state;
	const struct em_vec3 ns[] = { { 0, 0, 1 }, { 0, 0, -1 }, { 0, 1, 0 }, { 1, 0, 0 },
				      { 0.6, 0, -0.8 }, { 0.48, -0.6, 0.64 }, { 0, 1e-9, -1 } };
	for (size_t i = 0; i < sizeof ns / sizeof *ns; i++) {
		struct em_vec3 n = ns[i], t, b;
		em_vec3_unit(&n);
		em_warp_frame(n, &t, &b);
		assert_near(em_vec3_dot(t, t), 1, 1e-12);
		assert_near(em_vec3_dot(b, b), 1, 1e-12);
		assert_near(em_vec3_dot(t, b), 0, 1e-12);
		assert_near(em_vec3_dot(t, n), 0, 1e-12);
		assert_near(em_vec3_dot(b, n), 0, 1e-12);
		assert_near(em_vec3_dot(em_vec3_cross(t, b), n), 1, 1e-12);
		enum { COUNT = 4096 };
		double c1 = 0, c2 = 0;
		struct em_vec3 mean = em_vec3(0, 0, 0);
		for (uint32_t j = 0; j < COUNT; j++) {
			double u[2];
			em_qmc_2d(7, j, 0, u);
			struct em_vec3 d = em_warp_cosine(n, u);
			assert_near(em_vec3_dot(d, d), 1, 1e-12);
			double c = em_vec3_dot(d, n);
			assert_true(c >= 0);
			c1 += c / COUNT;
			c2 += c * c / COUNT;
			mean = em_vec3_add(mean, em_vec3_scale(d, 1.0 / COUNT));
		}
		assert_near(c1, 2.0 / 3, 1e-4);
		assert_near(c2, 0.5, 1e-4);
		assert_near(em_vec3_len(em_vec3_sub(mean, em_vec3_scale(n, 2.0 / 3))), 0, 1e-3);
	}
}

/* warp.h's atan2 against libm's over the upper half plane: every
 * octant, the reduction's seams (t = 0.66, the diagonals), and values
 * from tiny to huge. */
static void warp_atan2__upper_half_plane__libm_to_a_few_ulps(void **state)
{
	(void)state;
	enum { COUNT = 20000 };
	for (int i = 0; i <= COUNT; i++) {
		double a = EM_PI * i / COUNT;
		const double r[] = { 1, 1e-300, 3e-9, 0.7, 2, 1e12 };
		for (size_t k = 0; k < sizeof r / sizeof *r; k++) {
			double y = fabs(r[k] * sin(a)), x = r[k] * cos(a);
			double got = em_warp_atan2(y, x), want = atan2(y, x);
			if (!(fabs(got - want) <= 4e-16 * fabs(want) + 1e-320))
				fail_msg("atan2(%.17g, %.17g): %.17g, libm %.17g", y, x, got, want);
		}
	}
	const double seam[][2] = { { 0.66, 1 }, { 0.6600000000000001, 1 }, { 1, 0.66 }, { 1, 1 },
				   { 1, -1 }, { 1, -0.66 }, { 0, 1 }, { 0, -1 }, { 1, 0 } };
	for (size_t k = 0; k < sizeof seam / sizeof *seam; k++) {
		double got = em_warp_atan2(seam[k][0], seam[k][1]), want = atan2(seam[k][0], seam[k][1]);
		if (!(fabs(got - want) <= 4e-16 * fabs(want)))
			fail_msg("atan2(%.17g, %.17g): %.17g, libm %.17g", seam[k][0], seam[k][1], got, want);
	}
	assert_true(em_warp_atan2(0, 0) == 0);
}

/* warp.h's sincos against libm's over its whole range, quadrant ends
 * included, to a few ulps. */
static void warp_sincos__zero_to_two_pi__libm_to_a_few_ulps(void **state)
{
	(void)state;
	enum { COUNT = 100000 };
	for (int i = 0; i <= COUNT; i++) {
		double x = 2 * EM_PI * i / COUNT, sx, cx;
		em_warp_sincos(x, &sx, &cx);
		if (!(fabs(sx - sin(x)) <= 5e-16 && fabs(cx - cos(x)) <= 5e-16))
			fail_msg("x %.17g: sin %.17g cos %.17g, libm %.17g %.17g", x, sx, cx,
				 sin(x), cos(x));
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(warp__frame_and_cosine_sampler__orthonormal_with_cosine_moments),
		cmocka_unit_test(warp_sincos__zero_to_two_pi__libm_to_a_few_ulps),
		cmocka_unit_test(warp_atan2__upper_half_plane__libm_to_a_few_ulps),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
