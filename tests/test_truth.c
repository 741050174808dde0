/* test_truth.c: reference shading against analysis (a lambert surface
 * under a constant and a cosine sky, a mirror's one ray, GGX at
 * roughness 0 as Schlick's Fresnel), the DFG albedo, and a brute-force
 * quadrature of the GGX BRDF written out again; Monte Carlo tolerances
 * from the spread of batch means. */
#include <stdbool.h>

#include "test_util.h"

#include "envmap/dfg.h"
#include "envmap/prefilter.h"
#include "envmap/truth.h"

/* ---- radiance functions ---- */

static void constant_one(const void *ctx, struct em_vec3 org, struct em_vec3 dir,
			 uint64_t key, uint32_t index, uint32_t dim0, double L[3])
{
	(void)ctx, (void)org, (void)dir, (void)key, (void)index, (void)dim0;
	L[0] = L[1] = L[2] = 1.0;
}

/* A cosine sky: max(d.z, 0) in every channel. */
static void cosine_sky(const void *ctx, struct em_vec3 org, struct em_vec3 dir,
		       uint64_t key, uint32_t index, uint32_t dim0, double L[3])
{
	(void)ctx, (void)org, (void)key, (void)index, (void)dim0;
	L[0] = L[1] = L[2] = fmax(dir.z, 0.0);
}

/* Smooth, asymmetric, a channel each. */
static void lumpy(struct em_vec3 d, double L[3])
{
	L[0] = (1.0 + d.x) * (1.0 + d.x);
	L[1] = (1.0 + d.y) * (1.0 + d.y);
	L[2] = 1.0 + d.z + 0.5 * d.x * d.y;
}

static void lumpy_fn(const void *ctx, struct em_vec3 org, struct em_vec3 dir,
		     uint64_t key, uint32_t index, uint32_t dim0, double L[3])
{
	(void)ctx, (void)org, (void)key, (void)index, (void)dim0;
	lumpy(dir, L);
}

/* Records what it was called with; L = (dir, index). */
struct record {
	struct em_vec3 org, dir;
	uint32_t dim0, calls;
	uint64_t key;
	double index_sum;
};

static void recorder(const void *ctx, struct em_vec3 org, struct em_vec3 dir,
		     uint64_t key, uint32_t index, uint32_t dim0, double L[3])
{
	struct record *r = (struct record *)ctx; /* the test's, single-threaded */
	r->org = org;
	r->dir = dir;
	r->key = key;
	r->dim0 = dim0;
	r->calls++;
	r->index_sum += index;
	L[0] = dir.x + 2.0;
	L[1] = dir.y + 2.0;
	L[2] = (double)index;
}

/* ---- helpers ---- */

/* The material s names (which must parse) with colour c0, c1, c2. */
static struct em_mat mat(const char *s, double c0, double c1, double c2)
{
	struct em_mat m;
	assert_int_equal(em_mat_parse(s, &m), EM_OK);
	m.color[0] = c0;
	m.color[1] = c1;
	m.color[2] = c2;
	return m;
}

static struct em_vec3 unit(double x, double y, double z)
{
	struct em_vec3 v = em_vec3(x, y, z);
	assert_true(em_vec3_normalize(&v));
	return v;
}

/* The mean over `batches` shards of `per` samples and 5 standard errors
 * of it (from the batch means' spread), per channel. */
static void shade_stats(const struct em_mat *m, em_truth_radiance_fn f,
			struct em_vec3 n, struct em_vec3 wo, int batches, uint32_t per,
			double mean[3], double tol[3])
{
	double s[3] = { 0 }, s2[3] = { 0 };
	for (int b = 0; b < batches; b++) {
		double o[3];
		em_truth_shade(m, f, NULL, em_vec3(0, 0, 0), n, wo, 77, (uint32_t)b * per,
			       per, 3, o);
		for (int k = 0; k < 3; k++) {
			s[k] += o[k];
			s2[k] += o[k] * o[k];
		}
	}
	for (int k = 0; k < 3; k++) {
		mean[k] = s[k] / batches;
		double var = fmax(0.0, s2[k] / batches - mean[k] * mean[k]);
		tol[k] = 5.0 * sqrt(var / (batches - 1)) + 1e-12;
	}
}

/* ---- em_mat_parse ---- */

static void mat_parse__names_and_roughness(void **state)
{
	(void)state;
	struct em_mat m;
	assert_int_equal(em_mat_parse("mirror", &m), EM_OK);
	assert_int_equal(m.kind, EM_MAT_MIRROR);
	assert_true(m.color[0] == 1 && m.color[1] == 1 && m.color[2] == 1);
	assert_int_equal(em_mat_parse("lambert", &m), EM_OK);
	assert_int_equal(m.kind, EM_MAT_LAMBERT);
	assert_int_equal(em_mat_parse("ggx:0.25", &m), EM_OK);
	assert_int_equal(m.kind, EM_MAT_GGX);
	assert_true(m.roughness == 0.25);
	assert_true(m.color[0] == 1 && m.color[1] == 1 && m.color[2] == 1);
	assert_int_equal(em_mat_parse("ggx:0", &m), EM_OK);
	assert_true(m.roughness == 0.0);
	assert_int_equal(em_mat_parse("ggx:1", &m), EM_OK);
	assert_true(m.roughness == 1.0);
	assert_int_equal(em_mat_parse("ggx:.5", &m), EM_OK);
	assert_true(m.roughness == 0.5);
}

static void mat_parse__refuses_unknown_and_out_of_range(void **state)
{
	(void)state;
	struct em_mat m = { EM_MAT_LAMBERT, 0.75, { 0.5, 0.5, 0.5 } };
	assert_int_equal(em_mat_parse("ggx:2", &m), EM_ERR_RANGE);
	assert_int_equal(em_mat_parse("ggx:-0.1", &m), EM_ERR_RANGE);
	assert_int_equal(em_mat_parse("ggx:1.0000001", &m), EM_ERR_RANGE);
	const char *bad[] = { "ggx:", "ggx:x", "glass", "ggx", "ggx:0.5x", "ggx: 0.5",
			      "ggx:nan", "ggx:inf", "Mirror", "mirror ", "", "lambert:1" };
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++)
		assert_int_equal(em_mat_parse(bad[i], &m), EM_ERR_INVALID);
	assert_int_equal(em_mat_parse(NULL, &m), EM_ERR_INVALID);
	/* untouched on failure */
	assert_int_equal(m.kind, EM_MAT_LAMBERT);
	assert_true(m.roughness == 0.75 && m.color[1] == 0.5);
}

/* ---- mirror ---- */

/* One direction, R = I - 2 (N.I) N of I = -wo, worked by hand: n = +z,
 * wo = (1, 0, 1) / sqrt 2 -> (-1, 0, 1) / sqrt 2; L times the colour
 * exactly, f's samples index0 .. index0 + spp - 1 with dim0 untouched. */
static void truth_shade__mirror__reflection_exactly(void **state)
{
	(void)state;
	struct em_mat m = mat("mirror", 0.5, 0.25, 2.0);
	struct record rec = { 0 };
	double out[3];
	struct em_vec3 p = em_vec3(1, 2, 3);
	em_truth_shade(&m, recorder, &rec, p, em_vec3(0, 0, 1), unit(1, 0, 1), 9, 10, 4,
		       5, out);
	double s = sqrt(0.5);
	assert_int_equal(rec.calls, 4);
	assert_int_equal(rec.dim0, 5);
	assert_true(rec.key == 9);
	assert_near(rec.index_sum, 10 + 11 + 12 + 13, 0);
	assert_near(rec.dir.x, -s, 1e-15);
	assert_near(rec.dir.y, 0, 1e-15);
	assert_near(rec.dir.z, s, 1e-15);
	assert_true(rec.org.x == 1 && rec.org.y == 2 && rec.org.z == 3);
	assert_near(out[0], 0.5 * (2 - s), 1e-15);
	assert_near(out[1], 0.25 * 2, 1e-15);
	assert_near(out[2], 2.0 * 11.5, 1e-13);
	/* a tilted normal: the reflection's angle to n equals wo's and lies
	 * in their plane */
	struct em_vec3 n = unit(0.3, -0.5, 0.8), wo = unit(-0.2, 0.5, 0.6);
	em_truth_shade(&m, recorder, &rec, p, n, wo, 9, 0, 1, 0, out);
	assert_near(em_vec3_dot(rec.dir, n), em_vec3_dot(wo, n), 1e-15);
	assert_near(em_vec3_dot(em_vec3_cross(n, wo), rec.dir), 0, 1e-15);
	assert_near(em_vec3_len(em_vec3_add(rec.dir, wo)), 2 * em_vec3_dot(wo, n), 1e-15);
}

/* ---- lambert ---- */

/* A constant radiance 1: every cosine-weighted sample weighs the albedo. */
static void truth_shade__lambert_constant__albedo(void **state)
{
	(void)state;
	struct em_mat m = mat("lambert", 0.2, 0.5, 0.8);
	double out[3];
	em_truth_shade(&m, constant_one, NULL, em_vec3(0, 0, 0), unit(1, 2, 3),
		       unit(0, 0, 1), 5, 0, 1000, 0, out);
	for (int k = 0; k < 3; k++)
		assert_near(out[k], m.color[k], 1e-14);
	em_truth_shade(&m, constant_one, NULL, em_vec3(0, 0, 0), unit(1, 2, 3),
		       unit(0, 0, 1), 5, 0, 0, 0, out);
	assert_true(out[0] == 0 && out[1] == 0 && out[2] == 0); /* spp 0 */
}

/* Under L = max(d.z, 0), a normal at theta from +z receives E =
 * int max(l.z, 0) max(n.l, 0) dl = (2/3) ((pi - theta) cos theta +
 * sin theta); the surface sends albedo E / pi. The directions must be
 * cosine-distributed about n for this to hold at every tilt. */
static void truth_shade__lambert_cosine_sky__analytic_irradiance(void **state)
{
	(void)state;
	struct em_mat m = mat("lambert", 1, 0.5, 1);
	const double thetas[] = { 0.0, 0.4, 1.0, M_PI / 2, 2.2, 3.0, M_PI };
	for (size_t i = 0; i < sizeof thetas / sizeof *thetas; i++) {
		double t = thetas[i];
		struct em_vec3 n = em_vec3(sin(t) * cos(0.7), sin(t) * sin(0.7), cos(t));
		double mean[3], tol[3];
		shade_stats(&m, cosine_sky, n, n, 64, 4096, mean, tol);
		double want = (2.0 / 3.0) * ((M_PI - t) * cos(t) + sin(t)) / M_PI;
		assert_near(mean[0], want, tol[0]);
		assert_near(mean[1], 0.5 * want, tol[1]);
		assert_true(tol[0] < 0.01);
	}
}

/* ---- GGX ---- */

/* Roughness 0 is a mirror with Schlick's Fresnel: F0 + (1 - F0) (1 -
 * n.v)^5 times the reflected radiance, every sample. */
static void truth_shade__ggx_roughness_0__schlick_mirror(void **state)
{
	(void)state;
	struct em_mat m = mat("ggx:0", 0.04, 0.5, 1.0);
	struct em_vec3 n = unit(0.3, -0.5, 0.8), wo = unit(-0.2, 0.5, 0.6);
	double nov = em_vec3_dot(n, wo), out[3];
	struct em_vec3 r = em_vec3_sub(em_vec3_scale(n, 2 * nov), wo);
	double Lr[3];
	lumpy(r, Lr);
	em_truth_shade(&m, lumpy_fn, NULL, em_vec3(0, 0, 0), n, wo, 3, 0, 64, 0, out);
	double fc = pow(1 - nov, 5);
	for (int k = 0; k < 3; k++)
		assert_near(out[k], (m.color[k] + (1 - m.color[k]) * fc) * Lr[k], 1e-9);
}

/* Constant radiance 1: the directional albedo, F0 x + y of the DFG
 * terms (em_dfg, converged with many Hammersley points), at several
 * roughnesses and views, within the Monte Carlo error. */
static void truth_shade__ggx_constant__dfg_albedo(void **state)
{
	(void)state;
	const double pts[][2] = { { 0.9, 0.25 }, { 0.5, 0.5 }, { 0.2, 0.8 },
				  { 1.0, 0.1 }, { 0.1, 1.0 }, { 0.05, 0.3 } };
	struct em_mat m = mat("ggx:0.5", 0.04, 0.5, 1.0);
	struct em_vec3 n = unit(-0.4, 0.2, 0.7);
	/* a tangent about n for views at a given n.v */
	struct em_vec3 t = em_vec3_cross(n, em_vec3(0, 0, 1));
	assert_true(em_vec3_normalize(&t));
	for (size_t i = 0; i < sizeof pts / sizeof *pts; i++) {
		double nov = pts[i][0];
		m.roughness = pts[i][1];
		struct em_vec3 wo = em_vec3_add(em_vec3_scale(n, nov),
						em_vec3_scale(t, sqrt(1 - nov * nov)));
		double mean[3], tol[3], dfg[2];
		shade_stats(&m, constant_one, n, wo, 64, 4096, mean, tol);
		em_dfg(nov, m.roughness, false, 1 << 16, dfg);
		for (int k = 0; k < 3; k++)
			assert_near(mean[k], m.color[k] * dfg[0] + dfg[1], tol[k] + 1e-4);
	}
}

/* int f(v, l) <n.l> L(l) dl for f = D G2 F / (4 n.l n.v) written out
 * again (Smith Lambda, Schlick), by the midpoint rule in (theta, phi)
 * about n in a frame of the test's own. */
static void ggx_brute(struct em_vec3 n, struct em_vec3 wo, double r, const double f0[3],
		      double out[3])
{
	double a = r * r, a2 = a * a, nov = em_vec3_dot(n, wo);
	struct em_vec3 t = em_vec3_cross(n, em_vec3(1, 0, 0));
	assert_true(em_vec3_normalize(&t));
	struct em_vec3 b = em_vec3_cross(n, t);
	enum { NT = 1200, NP = 1600 };
	out[0] = out[1] = out[2] = 0;
	double lv = (-1 + sqrt(1 + a2 * (1 - nov * nov) / (nov * nov))) / 2;
	for (int i = 0; i < NT; i++) {
		double th = (i + 0.5) * (M_PI / 2) / NT, st = sin(th), nol = cos(th);
		double ll = (-1 + sqrt(1 + a2 * (1 - nol * nol) / (nol * nol))) / 2;
		double g = 1 / (1 + lv + ll);
		for (int k = 0; k < NP; k++) {
			double ph = (k + 0.5) * 2 * M_PI / NP;
			struct em_vec3 l = em_vec3_add(
				em_vec3_add(em_vec3_scale(t, st * cos(ph)),
					    em_vec3_scale(b, st * sin(ph))),
				em_vec3_scale(n, nol));
			struct em_vec3 h = em_vec3_add(l, wo);
			em_vec3_normalize(&h);
			double voh = em_vec3_dot(wo, h);
			double d = a2 / (M_PI * pow(em_vec3_dot(n, h) * em_vec3_dot(n, h) *
							    (a2 - 1) + 1, 2));
			double fc = pow(1 - voh, 5), L[3];
			lumpy(l, L);
			double w = d * g / (4 * nov) * st * (M_PI / 2) / NT * 2 * M_PI / NP;
			for (int c = 0; c < 3; c++)
				out[c] += (f0[c] + (1 - f0[c]) * fc) * w * L[c];
		}
	}
}

/* A lit scene with structure: the directions and weights together,
 * against the brute force, at three roughnesses, a tilted normal and a
 * view off every axis. */
static void truth_shade__ggx_lumpy_sky__brute_force(void **state)
{
	(void)state;
	struct em_mat m = mat("ggx:0.5", 0.9, 0.3, 0.04);
	struct em_vec3 n = unit(0.3, -0.5, 0.8);
	/* n.v 0.80, then 0.21 (towards the ball's rim) */
	const struct em_vec3 wos[2] = { unit(0.2, 0.1, 0.9), unit(-0.2, 0.5, 0.6) };
	const double rs[] = { 0.3, 0.6, 0.95, 0.6 };
	for (size_t i = 0; i < sizeof rs / sizeof *rs; i++) {
		struct em_vec3 wo = wos[i == 3];
		m.roughness = rs[i];
		double mean[3], tol[3], want[3];
		shade_stats(&m, lumpy_fn, n, wo, 64, 4096, mean, tol);
		ggx_brute(n, wo, rs[i], m.color, want);
		for (int k = 0; k < 3; k++)
			assert_near(mean[k], want[k], tol[k] + 2e-4 * want[k]);
	}
}

/* The contract's bookkeeping: f gets the dimensions above the shading's
 * two, a pure function of its arguments, shards that add up. */
static void truth_shade__keyed__deterministic_and_shardable(void **state)
{
	(void)state;
	const char *mats[] = { "lambert", "ggx:0.4" };
	struct em_vec3 n = unit(0.1, 0.2, 0.9), wo = unit(0.5, -0.1, 0.8);
	for (int i = 0; i < 2; i++) {
		struct em_mat m;
		assert_int_equal(em_mat_parse(mats[i], &m), EM_OK);
		struct record rec = { 0 };
		double a[3], b[3], c[3], d[3];
		em_truth_shade(&m, recorder, &rec, em_vec3(0, 0, 0), n, wo, 11, 0, 256, 7, a);
		assert_int_equal(rec.dim0, 7 + EM_TRUTH_DIMS);
		assert_int_equal(EM_TRUTH_DIMS, 2); /* one 2D point */
		assert_true(rec.key == 11);
		assert_true(rec.calls > 0 && rec.calls <= 256);
		em_truth_shade(&m, lumpy_fn, NULL, em_vec3(0, 0, 0), n, wo, 11, 0, 256, 7, a);
		em_truth_shade(&m, lumpy_fn, NULL, em_vec3(0, 0, 0), n, wo, 11, 0, 256, 7, b);
		assert_memory_equal(a, b, sizeof a);
		em_truth_shade(&m, lumpy_fn, NULL, em_vec3(0, 0, 0), n, wo, 11, 0, 128, 7, c);
		em_truth_shade(&m, lumpy_fn, NULL, em_vec3(0, 0, 0), n, wo, 11, 128, 128, 7, d);
		for (int k = 0; k < 3; k++)
			assert_near(a[k], (c[k] + d[k]) / 2, 1e-12);
		/* another key, another estimate */
		em_truth_shade(&m, lumpy_fn, NULL, em_vec3(0, 0, 0), n, wo, 12, 0, 256, 7, b);
		assert_true(a[0] != b[0]);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(mat_parse__names_and_roughness),
		cmocka_unit_test(mat_parse__refuses_unknown_and_out_of_range),
		cmocka_unit_test(truth_shade__mirror__reflection_exactly),
		cmocka_unit_test(truth_shade__lambert_constant__albedo),
		cmocka_unit_test(truth_shade__lambert_cosine_sky__analytic_irradiance),
		cmocka_unit_test(truth_shade__ggx_roughness_0__schlick_mirror),
		cmocka_unit_test(truth_shade__ggx_constant__dfg_albedo),
		cmocka_unit_test(truth_shade__ggx_lumpy_sky__brute_force),
		cmocka_unit_test(truth_shade__keyed__deterministic_and_shardable),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
