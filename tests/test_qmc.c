/* test_qmc.c: the sample sequence (qmc.h): every pair of dimensions
 * (2g, 2g + 1) of 2^m points is a (0,m,2)-net, for prefixes and aligned
 * blocks, and uniform random points are not (so the check can fail);
 * values in [0, 1), deterministic, other keys other points, pairs
 * uncorrelated with one another. */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "envmap/qmc.h"
#include "test_util.h"

enum { M = 12, N = 1 << M };

/* True when the n = 2^m points p are a (0,m,2)-net: each cell of every
 * 2^a x 2^(m-a) grid, a = 0..m, holds exactly one; the first cell that
 * does not is printed. */
static bool is_net(const double (*p)[2], int m)
{
	int n = 1 << m;
	int *count = malloc((size_t)n * sizeof *count);
	bool ok = count != NULL;
	for (int a = 0; ok && a <= m; a++) {
		memset(count, 0, (size_t)n * sizeof *count);
		for (int i = 0; i < n; i++) {
			int cx = (int)(p[i][0] * (double)(1 << a));
			int cy = (int)(p[i][1] * (double)(1 << (m - a)));
			count[cx << (m - a) | cy]++;
		}
		for (int c = 0; ok && c < n; c++)
			if (count[c] != 1) {
				print_message("grid 2^%d x 2^%d: cell %d holds %d points\n", a,
					      m - a, c, count[c]);
				ok = false;
			}
	}
	free(count);
	return ok;
}

/* Dimensions dim, dim + 1 of points first .. first + n - 1 of key. */
static void points(uint64_t key, uint32_t first, int n, uint32_t dim, double (*p)[2])
{
	for (int i = 0; i < n; i++)
		em_qmc_2d(key, first + (uint32_t)i, dim, p[i]);
}

static void qmc_2d__first_4096_points__one_per_elementary_interval(void **state)
{
	(void)state;
	static double p[N][2];
	const uint64_t keys[] = { 0, 1, 0x123456789abcdefu, UINT64_MAX };
	const uint32_t dims[] = { 0, 2, 4, 10, 62, 1000 };
	for (size_t k = 0; k < sizeof keys / sizeof *keys; k++)
		for (size_t d = 0; d < sizeof dims / sizeof *dims; d++) {
			points(keys[k], 0, N, dims[d], p);
			if (!is_net((const double (*)[2])p, M))
				fail_msg("key %zu, dims %u-%u: not a (0,%d,2)-net", k, dims[d],
					 dims[d] + 1, M);
		}
}

/* The shards and progressive rounds of a bake take aligned blocks of
 * indices: each must be as stratified as a prefix. */
static void qmc_2d__aligned_blocks_of_256__one_per_elementary_interval(void **state)
{
	(void)state;
	static double p[256][2];
	const uint32_t firsts[] = { 256, 5 * 256, 0xffffff00u };
	for (size_t f = 0; f < sizeof firsts / sizeof *firsts; f++)
		for (uint32_t dim = 0; dim < 8; dim += 2) {
			points(7, firsts[f], 256, dim, p);
			if (!is_net((const double (*)[2])p, 8))
				fail_msg("block at %u, dims %u-%u: not a (0,8,2)-net", firsts[f],
					 dim, dim + 1);
		}
}

/* The counter-check: independent uniform points (splitmix64) fail the
 * same test, at every size from 16 points. */
static void qmc_2d__uniform_random_points__not_a_net(void **state)
{
	(void)state;
	static double p[N][2];
	uint64_t s = 1;
	for (int m = 4; m <= M; m += 4) {
		for (int i = 0; i < 1 << m; i++)
			for (int c = 0; c < 2; c++) {
				uint64_t z = (s += 0x9e3779b97f4a7c15u);
				z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
				z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
				p[i][c] = (double)((z ^ (z >> 31)) >> 11) * 0x1p-53;
			}
		assert_false(is_net((const double (*)[2])p, m));
	}
}

static void qmc_1d__any_key_index_dim__in_unit_interval_and_deterministic(void **state)
{
	(void)state;
	const uint32_t indices[] = { 0, 1, 2, 3, 1000, 0x7fffffffu, 0x80000000u, 0xfffffffeu,
				     0xffffffffu };
	double lo = 1, hi = 0;
	for (uint64_t key = 0; key < 64; key++)
		for (size_t i = 0; i < sizeof indices / sizeof *indices; i++)
			for (uint32_t dim = 0; dim < 40; dim++) {
				double x = em_qmc_1d(key * 0x9e3779b97f4a7c15u, indices[i], dim);
				double y[2];
				em_qmc_2d(key * 0x9e3779b97f4a7c15u, indices[i], dim, y);
				assert_true(x >= 0 && x < 1);
				assert_true(x == y[0]);
				assert_true(em_qmc_1d(key * 0x9e3779b97f4a7c15u, indices[i],
						      dim + 1) == y[1]);
				lo = x < lo ? x : lo;
				hi = x > hi ? x : hi;
			}
	/* and they spread over it */
	assert_true(lo < 0.01 && hi > 0.99);
}

static void qmc_1d__other_keys__other_points(void **state)
{
	(void)state;
	int same = 0;
	for (uint32_t i = 0; i < 256; i++)
		for (uint32_t dim = 0; dim < 8; dim++)
			same += em_qmc_1d(1, i, dim) == em_qmc_1d(2, i, dim);
	assert_int_equal(same, 0);
}

/* Pearson correlation of dimensions d0 and d1 over the first N points. */
static double correlation(uint64_t key, uint32_t d0, uint32_t d1)
{
	double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
	for (uint32_t i = 0; i < N; i++) {
		double x = em_qmc_1d(key, i, d0), y = em_qmc_1d(key, i, d1);
		sx += x;
		sy += y;
		sxx += x * x;
		syy += y * y;
		sxy += x * y;
	}
	double n = N;
	return (sxy - sx * sy / n) / sqrt((sxx - sx * sx / n) * (syy - sy * sy / n));
}

/* Pairs are copies of one net: unshuffled or unscrambled, dimension 2 would
 * follow dimension 0 (correlation near 1). Independent uniforms give
 * |r| ~ 1/sqrt(4096) = 0.016. */
static void qmc_1d__dimensions_of_other_pairs__uncorrelated(void **state)
{
	(void)state;
	const uint32_t pairs[][2] = { { 0, 2 }, { 1, 3 }, { 0, 3 }, { 1, 2 }, { 2, 4 }, { 4, 10 },
				      { 5, 11 } };
	for (uint64_t key = 1; key <= 3; key++)
		for (size_t k = 0; k < sizeof pairs / sizeof *pairs; k++) {
			double r = correlation(key, pairs[k][0], pairs[k][1]);
			if (!(fabs(r) < 0.06))
				fail_msg("key %u, dims %u and %u: correlation %g", (unsigned)key,
					 pairs[k][0], pairs[k][1], r);
		}
}

/* What the stratification buys: the mean of x * y (exactly 1/4) over
 * 4096 points, within 1e-4 (independent points: about 3e-3). */
static void qmc_2d__smooth_integrand__error_well_under_monte_carlo(void **state)
{
	(void)state;
	for (uint32_t dim = 0; dim < 12; dim += 2) {
		double s = 0, p[2];
		for (uint32_t i = 0; i < N; i++) {
			em_qmc_2d(42, i, dim, p);
			s += p[0] * p[1];
		}
		assert_near(s / N, 0.25, 1e-4);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(qmc_2d__first_4096_points__one_per_elementary_interval),
		cmocka_unit_test(qmc_2d__aligned_blocks_of_256__one_per_elementary_interval),
		cmocka_unit_test(qmc_2d__uniform_random_points__not_a_net),
		cmocka_unit_test(qmc_1d__any_key_index_dim__in_unit_interval_and_deterministic),
		cmocka_unit_test(qmc_1d__other_keys__other_points),
		cmocka_unit_test(qmc_1d__dimensions_of_other_pairs__uncorrelated),
		cmocka_unit_test(qmc_2d__smooth_integrand__error_well_under_monte_carlo),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
