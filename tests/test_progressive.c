/* test_progressive.c: the per-texel sample driver over synthetic keyed
 * sources: means and errors against closed forms, the same bits over
 * thread counts and row splits, shards that combine into the whole run,
 * adaptive sampling (flat texels stop before edges, the reached error
 * within the target, measured between two seeds) and the time budget. */
#include <omp.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "envmap/progressive.h"
#include "envmap/qmc.h"

/* A source of c * (lo + (hi - lo) u), c = bright where dir.x > edge, else
 * dark, u dimension 2 of the sample; counting samples per texel (found
 * by key among the target's). */
struct synth {
	double bright, dark, edge, lo, hi;
	const uint64_t *keys;
	int ntex;
	_Atomic uint32_t *count;
};

static void synth_radiance(const void *ctx, int n, const struct em_vec3 *dirs,
			   const uint64_t *keys, const uint32_t *index, double *rgb)
{
	const struct synth *s = ctx;
	for (int i = 0; i < n; i++) {
		double u = em_qmc_1d(keys[i], index[i], 2);
		double c = (dirs[i].x > s->edge ? s->bright : s->dark) * (s->lo + (s->hi - s->lo) * u);
		rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = c;
		for (int t = 0; s->count && t < s->ntex; t++)
			if (s->keys[t] == keys[i]) {
				atomic_fetch_add(&s->count[t], 1);
				break;
			}
	}
}

static struct em_keyed_source source(const struct synth *s)
{
	struct em_keyed_source src = { synth_radiance, s };
	return src;
}

/* The whole target g into an image (mean) and optionally error. */
static void run(const struct em_keyed_source *src, const struct em_layout_geom *g,
		const struct em_progressive_opts *o, struct em_image *mean,
		struct em_image *error, struct em_progressive_stats *st)
{
	assert_int_equal(em_image_init(mean, g->width, g->height, 0), EM_OK);
	if (error)
		assert_int_equal(em_image_init(error, g->width, g->height, 0), EM_OK);
	memset(st, 0, sizeof *st);
	assert_int_equal(em_progressive_rows(src, g, o, 0, g->height, mean->px,
					     error ? error->px : NULL, st), EM_OK);
}

static void progressive_rse__two_samples__closed_form(void **state)
{
	(void)state;
	/* samples 1 and 3: mean 2, unbiased variance 2, error sqrt(2 / 2) */
	assert_near(em_progressive_rse(4, 10, 2), 0.5, 1e-15);
	assert_near(em_progressive_rse(0, 0, 7), 0.0, 0.0);
	assert_near(em_progressive_rse(6, 12, 3), 0.0, 0.0); /* 2, 2, 2 */
	assert_true(isinf(em_progressive_rse(3, 9, 1)));
}

/* Values 0.5 .. 1.5 times 2 (u uniform): the mean of each texel is the
 * average of its own samples, which the test recomputes from qmc.h. */
static void progressive_rows__mean_and_error__the_samples_own(void **state)
{
	(void)state;
	struct em_layout_geom g;
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_LATLONG, 4), EM_OK);
	struct synth s = { 2, 2, 0, 0.5, 1.5, NULL, 0, NULL };
	struct em_keyed_source src = source(&s);
	struct em_progressive_opts o;
	em_progressive_opts_init(&o);
	o.seed = 7;
	o.spp = 9;
	o.scale = 0.5f;
	struct em_image mean, err;
	struct em_progressive_stats st;
	run(&src, &g, &o, &mean, &err, &st);
	assert_true(st.texels == 32 && st.samples == 32 * 9);
	assert_int_equal(st.spp_min, 9);
	assert_int_equal(st.spp_max, 9);
	for (int row = 0; row < g.height; row++)
		for (int col = 0; col < g.width; col++) {
			uint64_t key = em_progressive_key(7, col, row, g.width);
			double sum = 0, sq = 0;
			for (uint32_t i = 0; i < 9; i++) {
				double v = 2 * (0.5 + em_qmc_1d(key, i, 2));
				sum += v;
				sq += v * v;
			}
			double m = sum / 9, se = sqrt((sq - sum * m) / 8 / 9);
			const float *p = em_image_at(&mean, col, row), *e = em_image_at(&err, col, row);
			assert_near(p[0], 0.5 * m, 1e-6);
			assert_near(p[3], 1.0, 0.0);
			assert_near(e[1], 0.5 * se, 1e-6);
		}
	em_image_release(&mean);
	em_image_release(&err);
}

/* A sphere map of size n over an edge at x = 0.1 (3 : 0.25, each times
 * 0.2 .. 1.8), default options. */
static void sphere_edge(struct em_layout_geom *g, int n, struct synth *s,
			struct em_keyed_source *src, struct em_progressive_opts *o)
{
	assert_int_equal(em_layout_geom_init(g, EM_LAYOUT_SPHERE, n), EM_OK);
	*s = (struct synth){ 3, 0.25, 0.1, 0.2, 1.8, NULL, 0, NULL };
	*src = source(s);
	em_progressive_opts_init(o);
}

/* One call or one per row, one thread or two: the same bits. */
static void progressive_rows__threads_and_row_splits__same_bits(void **state)
{
	(void)state;
	struct em_layout_geom g;
	struct synth s;
	struct em_keyed_source src;
	struct em_progressive_opts o;
	sphere_edge(&g, 24, &s, &src, &o);
	o.spp = 13;
	struct em_image a, b;
	struct em_progressive_stats st;
	omp_set_num_threads(1);
	run(&src, &g, &o, &a, NULL, &st);
	omp_set_num_threads(2);
	assert_int_equal(em_image_init(&b, g.width, g.height, 0), EM_OK);
	for (int row = 0; row < g.height; row++)
		assert_int_equal(em_progressive_rows(&src, &g, &o, row, 1,
						     em_image_at(&b, 0, row), NULL, &st), EM_OK);
	assert_memory_equal(a.px, b.px, 4 * sizeof(float) * (size_t)g.width * g.height);
	em_image_release(&a);
	em_image_release(&b);
}

/* Sample ranges 0+5 and 5+7 weighed by their valid samples give the run
 * of 0+12, on a disc whose rim texels lose samples off the disc. */
static void progressive_rows__shards_weighed__equal_the_whole(void **state)
{
	(void)state;
	struct em_layout_geom g;
	struct synth s;
	struct em_keyed_source src;
	struct em_progressive_opts o;
	sphere_edge(&g, 16, &s, &src, &o);
	o.seed = 3;
	o.spp = 12;
	struct em_image whole, p1, p2;
	struct em_progressive_stats st;
	run(&src, &g, &o, &whole, NULL, &st);
	o.spp = 5;
	run(&src, &g, &o, &p1, NULL, &st);
	o.first = 5;
	o.spp = 7;
	run(&src, &g, &o, &p2, NULL, &st);
	int partial = 0;
	for (int row = 0; row < g.height; row++)
		for (int col = 0; col < g.width; col++) {
			uint32_t n1 = em_progressive_valid(&g, &o, col, row, 0, 5);
			uint32_t n2 = em_progressive_valid(&g, &o, col, row, 5, 7);
			partial += n1 + n2 > 0 && n1 + n2 < 12;
			const float *w = em_image_at(&whole, col, row);
			if (!n1 && !n2) {
				assert_near(w[3], 0.0, 0.0);
				continue;
			}
			double m = ((double)em_image_at(&p1, col, row)[0] * n1 +
				    (double)em_image_at(&p2, col, row)[0] * n2) / (n1 + n2);
			assert_near(m, w[0], 1e-6 * fabs((double)w[0]));
		}
	assert_true(partial > 0); /* the rim was exercised */
	em_image_release(&whole);
	em_image_release(&p1);
	em_image_release(&p2);
}

/* A latlong of 16 x 8 texels, every texel's key. */
static void keys_of(const struct em_layout_geom *g, uint64_t seed, uint64_t *keys)
{
	for (int row = 0; row < g->height; row++)
		for (int col = 0; col < g->width; col++)
			keys[row * g->width + col] = em_progressive_key(seed, col, row, g->width);
}

/* --noise: texels wholly on one side of the edge x = 0.3 (with their
 * row neighbours) stop before those it crosses, and the error reached (the spread between the
 * estimates of two seeds) is within the target. */
static void progressive_rows__noise__flat_stops_first_error_within(void **state)
{
	(void)state;
	struct em_layout_geom g;
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_LATLONG, 8), EM_OK);
	enum { NT = 128 };
	const double target = 0.025;
	uint64_t keys[NT];
	_Atomic uint32_t count[NT];
	struct em_image m[2];
	struct em_progressive_stats st;
	int flat_max = 0, nedge = 0;
	double edge_sum = 0;
	for (int seed = 1; seed <= 2; seed++) {
		keys_of(&g, (uint64_t)seed, keys);
		for (int t = 0; t < NT; t++)
			atomic_init(&count[t], 0);
		struct synth s = { 1, 0.1, 0.3, 0.75, 1.25, keys, NT, count };
		struct em_keyed_source src = source(&s);
		struct em_progressive_opts o;
		em_progressive_opts_init(&o);
		o.seed = (uint64_t)seed;
		o.spp = 4096;
		o.noise = target;
		run(&src, &g, &o, &m[seed - 1], NULL, &st);
		for (int row = 0; row < g.height; row++)
			for (int col = 0; col < g.width; col++) {
				/* whether the texel or a row neighbour (which the
				 * check looks at too) has corners on both sides */
				int side = 0;
				for (int k = 0; k < 4; k++) {
					struct em_vec3 d;
					double x = fmin(fmax(col - 1 + 3.0 * (k & 1), 0.001), g.width - 0.001);
					assert_true(em_layout_pos_to_dir(&g, x, row + 0.001 + 0.998 * (k >> 1),
									 &d));
					side |= d.x > 0.3 ? 1 : 2;
				}
				int n = (int)atomic_load(&count[row * g.width + col]);
				if (side == 3) {
					edge_sum += n;
					nedge++;
				} else {
					flat_max = n > flat_max ? n : flat_max;
				}
			}
	}
	assert_true(nedge > 4);
	assert_true(4 * flat_max < edge_sum / nedge); /* measured 64 against 3007 */
	/* var(m1 - m2) = 2 se^2 per texel */
	double sum = 0;
	for (int t = 0; t < NT; t++) {
		double a = (double)m[0].px[4 * t], b = (double)m[1].px[4 * t];
		sum += (a - b) * (a - b) / (2 * (0.25 * (a + b) * (a + b)));
	}
	double rse = sqrt(sum / NT); /* measured 0.0168 */
	/* only an upper bound: the estimate is the iid standard error, and
	 * the scrambled Sobol points converge faster, so the reached error is
	 * often far under the target (flat_max above shows the early stop) */
	assert_true(rse <= target);
	em_image_release(&m[0]);
	em_image_release(&m[1]);
}

/* --time: a budget long gone still gives every texel its first sample. */
static void progressive_rows__time_budget__first_pass_whole(void **state)
{
	(void)state;
	struct em_layout_geom g;
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_HCROSS, 8), EM_OK);
	struct synth s = { 1, 1, 0, 1, 1, NULL, 0, NULL };
	struct em_keyed_source src = source(&s);
	struct em_progress pr;
	atomic_init(&pr.done, 0);
	atomic_init(&pr.total, 0);
	struct em_progressive_opts o;
	em_progressive_opts_init(&o);
	o.spp = 1 << 20;
	o.seconds = 1e-9;
	o.progress = &pr;
	assert_true(em_progressive_total(&g, &o) == (uint64_t)6 * 64 << 20);
	struct em_image m;
	struct em_progressive_stats st;
	run(&src, &g, &o, &m, NULL, &st);
	assert_true(st.out_of_time);
	assert_true(st.texels == 6 * 64);
	assert_true(st.spp_min >= 1 && st.spp_max < 1024);
	assert_true(atomic_load(&pr.done) == st.samples);
	assert_near(em_image_at(&m, 8, 8)[0], 1.0, 0.0);
	em_image_release(&m);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(progressive_rse__two_samples__closed_form),
		cmocka_unit_test(progressive_rows__mean_and_error__the_samples_own),
		cmocka_unit_test(progressive_rows__threads_and_row_splits__same_bits),
		cmocka_unit_test(progressive_rows__shards_weighed__equal_the_whole),
		cmocka_unit_test(progressive_rows__noise__flat_stops_first_error_within),
		cmocka_unit_test(progressive_rows__time_budget__first_pass_whole),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
