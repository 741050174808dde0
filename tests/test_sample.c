/* test_sample.c: the sampler and the resampler over synthetic maps:
 * permutations exact, orientations pinned by self-direction maps, seams,
 * discs, latlong wrap, anti-aliasing, thread independence. */
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "envmap/cube.h"
#include "envmap/resample.h"

#define ALL_LAYOUTS(l) \
	for (enum em_layout l = 0; l < EM_LAYOUT_COUNT; l = (enum em_layout)(l + 1))

/* ---- procedural sources ---- */

typedef void (*pattern_fn)(struct em_vec3 d, float rgb[3]);

static void pattern_radiance(const void *ctx, int n, const struct em_vec3 *dirs,
			     const float *fp, float *rgba, float *res)
{
	(void)fp;
	for (int i = 0; res && i < n; i++)
		res[i] = 0.0f;
	pattern_fn f = *(const pattern_fn *)ctx;
	for (int i = 0; i < n; i++) {
		f(dirs[i], rgba + 4 * i);
		rgba[4 * i + 3] = 1.0f;
	}
}

static void self_dir(struct em_vec3 d, float rgb[3])
{
	rgb[0] = (float)d.x;
	rgb[1] = (float)d.y;
	rgb[2] = (float)d.z;
}

static void noise(struct em_vec3 d, float rgb[3])
{
	/* a deterministic hash of the direction: every texel differs */
	uint32_t h = (uint32_t)(int32_t)(d.x * 1e6) * 73856093u ^
		     (uint32_t)(int32_t)(d.y * 1e6) * 19349663u ^
		     (uint32_t)(int32_t)(d.z * 1e6) * 83492791u;
	rgb[0] = (float)(h & 1023);
	rgb[1] = (float)((h >> 10) & 1023);
	rgb[2] = (float)((h >> 20) & 1023);
}

static struct em_layout_geom geom(enum em_layout l, int n)
{
	struct em_layout_geom g;
	assert_int_equal(em_layout_geom_init(&g, l, n), EM_OK);
	return g;
}

/* Image of layout l at size n from pattern f, one sample per texel. */
static struct em_image render(pattern_fn *f, enum em_layout l, int n)
{
	struct em_source src = { pattern_radiance, f };
	struct em_resample_opts o;
	em_resample_opts_init(&o);
	o.filter = EM_FILTER_NEAREST;
	struct em_layout_geom g = geom(l, n);
	struct em_image img;
	assert_int_equal(em_resample(&src, &g, &o, &img), EM_OK);
	return img;
}

/* Converts img (layout a) to layout b at size n with filter f. */
static struct em_image convert(struct em_image *img, enum em_layout a, int na,
			       enum em_layout b, int nb, enum em_filter f)
{
	struct em_layout_geom ga = geom(a, na), gb = geom(b, nb);
	struct em_sampler *s;
	assert_int_equal(em_sampler_create(&s, img, &ga, f == EM_FILTER_AREA), EM_OK);
	struct em_image_source ctx;
	struct em_source src;
	em_source_image(&src, &ctx, s, f);
	struct em_resample_opts o;
	em_resample_opts_init(&o);
	o.filter = f;
	struct em_image out;
	assert_int_equal(em_resample(&src, &gb, &o, &out), EM_OK);
	em_sampler_free(s);
	return out;
}

static void convert_nearest__cube_permutations_are_exact(void **state)
{
	(void)state;
	static const enum em_layout cubes[] = {
		EM_LAYOUT_HCROSS, EM_LAYOUT_VCROSS, EM_LAYOUT_HSTRIP,
		EM_LAYOUT_VSTRIP, EM_LAYOUT_FACES,
	};
	pattern_fn f = noise;
	for (size_t a = 0; a < 5; a++)
		for (size_t b = 0; b < 5; b++) {
			struct em_image in = render(&f, cubes[a], 8);
			struct em_image ref = render(&f, cubes[a], 8);
			struct em_image mid = convert(&in, cubes[a], 8, cubes[b], 8,
						      EM_FILTER_NEAREST);
			struct em_image back = convert(&mid, cubes[b], 8, cubes[a], 8,
						       EM_FILTER_NEAREST);
			assert_int_equal(back.width, ref.width);
			assert_memory_equal(back.px, ref.px,
					    (size_t)ref.width * ref.height * 16);
			em_image_release(&in);
			em_image_release(&ref);
			em_image_release(&back);
		}
}

/* A map whose texels hold their own direction, converted to every layout:
 * each output texel must hold (about) its own direction. This pins every
 * orientation of docs/conventions.md through the whole engine. */
static void convert_self_direction_map__every_layout_pair(void **state)
{
	(void)state;
	pattern_fn f = self_dir;
	ALL_LAYOUTS(a) {
		int na = em_layout_is_cube(a) ? 48 : a == EM_LAYOUT_LATLONG ||
			 a == EM_LAYOUT_EXR_LATLONG ? 64 : 128;
		ALL_LAYOUTS(b) {
			struct em_image in = render(&f, a, na);
			struct em_image out = convert(&in, a, na, b, 12, EM_FILTER_BILINEAR);
			struct em_layout_geom gb = geom(b, 12);
			double worst = 0;
			for (int row = 0; row < gb.height; row++)
				for (int col = 0; col < gb.width; col++) {
					struct em_vec3 d;
					const float *t = em_image_at(&out, col, row);
					if (!em_layout_texel_to_dir(&gb, col, row, &d)) {
						assert_true(t[3] == 0.0f);
						continue;
					}
					assert_true(t[3] == 1.0f);
					struct em_vec3 v = em_vec3(t[0], t[1], t[2]);
					assert_true(em_vec3_normalize(&v));
					worst = fmax(worst, em_vec3_angle(v, d));
				}
			/* input texels are <= 0.05 rad (sphere's rim aside, where
			 * the disc squeezes the back pole) */
			double limit = a == EM_LAYOUT_SPHERE || a == EM_LAYOUT_ANGULAR ? 0.35 : 0.05;
			if (!(worst < limit))
				fail_msg("%s -> %s: worst %g rad", em_layout_name(a),
					 em_layout_name(b), worst);
			em_image_release(&out);
		}
	}
}

static void face_value(struct em_vec3 d, float rgb[3])
{
	double s, t;
	enum em_face f = em_cube_dir_to_face(d, &s, &t);
	float v = f == EM_FACE_PX ? 1.0f : f == EM_FACE_PZ ? 0.0f : 0.5f;
	rgb[0] = rgb[1] = rgb[2] = v;
}

static void sample_bilinear__blends_across_face_edges_every_cube_layout(void **state)
{
	(void)state;
	pattern_fn f = face_value;
	ALL_LAYOUTS(l) {
		if (!em_layout_is_cube(l) || l == EM_LAYOUT_EXR_CUBE)
			continue;
		struct em_image img = render(&f, l, 8);
		struct em_layout_geom g = geom(l, 8);
		struct em_sampler *s;
		assert_int_equal(em_sampler_create(&s, &img, &g, false), EM_OK);
		float rgba[4];
		/* on the +X | +Z edge: half of each face, never an empty cell */
		for (int k = -3; k <= 3; k++) {
			struct em_vec3 d = em_vec3(1, k * 0.25, 1);
			em_vec3_normalize(&d);
			em_sampler_sample(s, EM_FILTER_BILINEAR, d, 0, rgba);
			assert_near(rgba[0], 0.5, 1e-5);
			assert_near(rgba[3], 1.0, 0);
		}
		/* a quarter texel into +X: 3/4 of +X */
		struct em_vec3 d = em_cube_face_to_dir(EM_FACE_PX, 1.0 / 32, 0.5);
		em_vec3_normalize(&d);
		em_sampler_sample(s, EM_FILTER_BILINEAR, d, 0, rgba);
		assert_near(rgba[0], 0.75, 1e-5);
		em_sampler_free(s);
	}
}

static void one(struct em_vec3 d, float rgb[3])
{
	(void)d;
	rgb[0] = rgb[1] = rgb[2] = 1.0f;
}

static void sample_bilinear__disc_rim_uses_only_disc_texels(void **state)
{
	(void)state;
	pattern_fn f = one;
	enum em_layout discs[2] = { EM_LAYOUT_SPHERE, EM_LAYOUT_ANGULAR };
	for (int k = 0; k < 2; k++) {
		struct em_image img = render(&f, discs[k], 16);
		struct em_layout_geom g = geom(discs[k], 16);
		struct em_sampler *s;
		assert_int_equal(em_sampler_create(&s, &img, &g, true), EM_OK);
		for (int i = 0; i < 1000; i++) {
			double a = i * 0.0062831853, z = -0.9999 + i * 1e-6;
			struct em_vec3 d = em_vec3(cos(a) * sqrt(1 - z * z), sin(a) * sqrt(1 - z * z), z);
			float rgba[4];
			em_sampler_sample(s, EM_FILTER_BILINEAR, d, 0, rgba);
			assert_near(rgba[0], 1.0, 1e-5);
			em_sampler_sample(s, EM_FILTER_AREA, d, 0.01, rgba);
			assert_near(rgba[0], 1.0, 1e-5);
		}
		em_sampler_free(s);
	}
}

static void meridian(struct em_vec3 d, float rgb[3])
{
	/* 1 near the -Z meridian (the latlong's left and right edges) */
	float v = d.z < 0 && fabs(d.x) < 0.06 ? 1.0f : 0.0f;
	rgb[0] = rgb[1] = rgb[2] = v;
}

static void sample_bilinear__latlong_wraps_at_the_back(void **state)
{
	(void)state;
	pattern_fn f = meridian;
	struct em_image img = render(&f, EM_LAYOUT_LATLONG, 32);
	struct em_layout_geom g = geom(EM_LAYOUT_LATLONG, 32);
	/* the columns at both edges hold 1 */
	assert_near(em_image_at(&img, 0, 16)[0], 1.0, 0);
	assert_near(em_image_at(&img, 63, 16)[0], 1.0, 0);
	struct em_sampler *s;
	assert_int_equal(em_sampler_create(&s, &img, &g, false), EM_OK);
	float rgba[4];
	em_sampler_sample(s, EM_FILTER_BILINEAR, em_vec3(0, 0, -1), 0, rgba);
	assert_near(rgba[0], 1.0, 1e-6);
	em_sampler_free(s);
}

static void checker(struct em_vec3 d, float rgb[3])
{
	/* 512 x 256 cells in longitude and latitude */
	double u = atan2(d.x, d.z) / (2 * M_PI) + 0.5;
	double v = 0.5 - atan2(d.y, sqrt(d.x * d.x + d.z * d.z)) / M_PI;
	int c = ((int)floor(u * 512) + (int)floor(v * 256)) & 1;
	rgb[0] = rgb[1] = rgb[2] = (float)c;
}

static double rms_from_half(const struct em_image *img, const struct em_layout_geom *g)
{
	double se = 0;
	long n = 0;
	for (int row = 0; row < g->height; row++)
		for (int col = 0; col < g->width; col++) {
			const float *t = em_image_at(img, col, row);
			if (t[3] == 0.0f)
				continue;
			double e = (double)t[0] - 0.5;
			se += e * e;
			n++;
		}
	return sqrt(se / n);
}

static void convert_area__fine_checkerboard_averages_to_grey(void **state)
{
	(void)state;
	/* The latlong holds a checker of one texel cells; a 16-texel cube
	 * face sees ~1000 cells per texel, whose box-filtered value is 0.5. */
	pattern_fn f = checker;
	struct em_image in = render(&f, EM_LAYOUT_LATLONG, 256);
	struct em_image in2 = render(&f, EM_LAYOUT_LATLONG, 256);
	struct em_layout_geom go = geom(EM_LAYOUT_HCROSS, 16);
	struct em_image area = convert(&in, EM_LAYOUT_LATLONG, 256, EM_LAYOUT_HCROSS, 16,
				       EM_FILTER_AREA);
	struct em_image bil = convert(&in2, EM_LAYOUT_LATLONG, 256, EM_LAYOUT_HCROSS, 16,
				      EM_FILTER_BILINEAR);
	double ea = rms_from_half(&area, &go), eb = rms_from_half(&bil, &go);
	print_message("checker rms error: area %.4f bilinear %.4f\n", ea, eb);
	assert_true(ea < 0.03);
	assert_true(eb > 0.1);
	assert_true(ea * 10 < eb);
	em_image_release(&area);
	em_image_release(&bil);
}

static void resample__bit_identical_for_any_thread_count(void **state)
{
	(void)state;
	pattern_fn f = noise;
	struct em_image r[2];
	for (int k = 0; k < 2; k++) {
		omp_set_num_threads(k + 1);
		struct em_image in = render(&f, EM_LAYOUT_LATLONG, 64);
		r[k] = convert(&in, EM_LAYOUT_LATLONG, 64, EM_LAYOUT_HCROSS, 20,
			       EM_FILTER_AREA);
	}
	omp_set_num_threads(omp_get_num_procs());
	assert_memory_equal(r[0].px, r[1].px, (size_t)r[0].width * r[0].height * 16);
	em_image_release(&r[0]);
	em_image_release(&r[1]);
}

static void resample__rotation_yaw_90_moves_plus_z_to_plus_x(void **state)
{
	(void)state;
	/* rotating the environment by +90 degrees yaw about +Y carries what
	 * was at +Z to +X (right-handed: z -> x) */
	double m[3][3];
	em_rotation(90, 0, 0, m);
	struct em_vec3 d = em_vec3(1, 0, 0);
	/* target +X reads source m * (1,0,0) = +Z */
	double sx = m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z;
	double sz = m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z;
	assert_near(sx, 0.0, 1e-12);
	assert_near(sz, 1.0, 1e-12);
	em_mirror(m, 0);
	assert_near(m[2][0], -1.0, 1e-12);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(convert_nearest__cube_permutations_are_exact),
		cmocka_unit_test(convert_self_direction_map__every_layout_pair),
		cmocka_unit_test(sample_bilinear__blends_across_face_edges_every_cube_layout),
		cmocka_unit_test(sample_bilinear__disc_rim_uses_only_disc_texels),
		cmocka_unit_test(sample_bilinear__latlong_wraps_at_the_back),
		cmocka_unit_test(convert_area__fine_checkerboard_averages_to_grey),
		cmocka_unit_test(resample__bit_identical_for_any_thread_count),
		cmocka_unit_test(resample__rotation_yaw_90_moves_plus_z_to_plus_x),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
