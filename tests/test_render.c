/* test_render.c: the render camera's frame against its definition
 * (render.h), the mirror ball against the analytic reflection of every
 * pixel on a map that encodes its directions, the Lambert ball against
 * the brute-force irradiance over every texel of a real HDRI, GGX under
 * a uniform sky against the Monte Carlo reference, a
 * tessellated ball (the mesh path) against the analytic one, the box
 * proxy's intersection, and thread independence. */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_util.h"

#include "envmap/io.h"
#include "envmap/render.h"
#include "envmap/resample.h"
#include "../src/render/render_def.h"

#define DATA "tests/data/"

static double angle_deg(struct em_vec3 a, struct em_vec3 b)
{
	return em_vec3_angle(a, b) * 180.0 / M_PI;
}

static struct em_view view_of(const char *camera, double yaw, double pitch, int w, int h)
{
	struct em_camera c;
	struct em_view v;
	em_camera_init(&c);
	assert_int_equal(em_camera_parse(camera, &c), EM_OK);
	c.yaw = yaw;
	c.pitch = pitch;
	assert_int_equal(em_view_init(&v, &c, w, h), EM_OK);
	return v;
}

/* What a texel of direction_map holds, back to the direction. */
static struct em_vec3 px_dir(const float *px)
{
	return em_vec3((double)px[0] - 2, (double)px[1] - 2, (double)px[2] - 2);
}

/* ---- the camera ---- */

static void camera__default_view__looks_along_minus_z_with_x_right_y_up(void **state)
{
	(void)state;
	struct em_view v = view_of("persp:60", 0, 0, 100, 100);
	struct em_vec3 o, d;
	em_view_ray(&v, 50, 50, &o, &d);
	assert_true(angle_deg(d, em_vec3(0, 0, -1)) < 1e-9);
	assert_true(o.z > 1.0 && fabs(o.x) < 1e-12 && fabs(o.y) < 1e-12); /* from +Z */
	em_view_ray(&v, 100, 50, &o, &d); /* right edge: 30 degrees to +X */
	assert_near(angle_deg(d, em_vec3(0, 0, -1)), 30.0, 1e-9);
	assert_true(d.x > 0 && fabs(d.y) < 1e-12);
	em_view_ray(&v, 50, 0, &o, &d); /* top edge: towards +Y */
	assert_true(d.y > 0 && fabs(d.x) < 1e-12);
}

static void camera__yaw_90_looks_at_plus_x_pitch_90_up(void **state)
{
	(void)state;
	struct em_vec3 o, d;
	struct em_view v = view_of("persp:45", 90, 0, 64, 64);
	em_view_ray(&v, 32, 32, &o, &d);
	assert_true(angle_deg(d, em_vec3(1, 0, 0)) < 1e-9);
	assert_true(o.x < -1.0); /* the eye on -X */
	em_view_ray(&v, 64, 32, &o, &d); /* looking at +X, right is +Z */
	assert_true(d.z > 0);
	v = view_of("persp:45", 0, 90, 64, 64);
	em_view_ray(&v, 32, 32, &o, &d);
	assert_true(angle_deg(d, em_vec3(0, 1, 0)) < 1e-9);
	v = view_of("ortho", -90, 0, 64, 64);
	em_view_ray(&v, 32, 32, &o, &d);
	assert_true(angle_deg(d, em_vec3(-1, 0, 0)) < 1e-9);
}

static void camera__framing__ball_touches_top_edge(void **state)
{
	(void)state;
	const char *cams[] = { "persp:20", "persp:90", "persp:170", "ortho" };
	for (size_t i = 0; i < sizeof cams / sizeof *cams; i++) {
		struct em_view v = view_of(cams[i], 33, -12, 80, 50);
		struct em_vec3 o, d;
		em_view_ray(&v, 40, 0, &o, &d);
		/* distance from the origin to the ray's line */
		double t = -em_vec3_dot(o, d);
		assert_near(em_vec3_len(em_vec3_add(o, em_vec3_scale(d, t))), 1.0, 1e-9);
	}
}

static void camera_parse__fov_outside_0_180__range(void **state)
{
	(void)state;
	struct em_camera c;
	em_camera_init(&c);
	assert_int_equal(em_camera_parse("persp:0", &c), EM_ERR_RANGE);
	assert_int_equal(em_camera_parse("persp:180", &c), EM_ERR_RANGE);
	assert_int_equal(em_camera_parse("persp:-5", &c), EM_ERR_RANGE);
	assert_int_equal(em_camera_parse("persp:", &c), EM_ERR_INVALID);
	assert_int_equal(em_camera_parse("persp:9x", &c), EM_ERR_INVALID);
	assert_int_equal(em_camera_parse("fisheye", &c), EM_ERR_INVALID);
	assert_int_equal(em_camera_parse("persp:179.5", &c), EM_OK);
	assert_int_equal(c.kind, EM_CAMERA_PERSP);
	c.dist = 0.5; /* the eye inside the ball */
	struct em_view v;
	assert_int_equal(em_view_init(&v, &c, 8, 8), EM_ERR_RANGE);
}

/* ---- maps ---- */

/* A map whose texels hold their own direction (plus 2, to stay positive). */
static void dir_radiance(const void *ctx, int n, const struct em_vec3 *dirs,
			 const float *fp, float *rgba, float *res)
{
	(void)ctx;
	(void)fp;
	for (int i = 0; i < n; i++) {
		rgba[4 * i] = (float)(dirs[i].x + 2);
		rgba[4 * i + 1] = (float)(dirs[i].y + 2);
		rgba[4 * i + 2] = (float)(dirs[i].z + 2);
		rgba[4 * i + 3] = 1.0f;
		if (res)
			res[i] = 0.0f;
	}
}

static struct em_sampler *direction_map(int face)
{
	struct em_layout_geom g;
	struct em_resample_opts o;
	struct em_image img;
	struct em_source src = { dir_radiance, NULL };
	struct em_sampler *s;
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_HCROSS, face), EM_OK);
	em_resample_opts_init(&o);
	o.filter = EM_FILTER_NEAREST;
	assert_int_equal(em_resample(&src, &g, &o, &img), EM_OK);
	assert_int_equal(em_sampler_create(&s, &img, &g, true), EM_OK);
	return s;
}

static struct em_sampler *load_map(const char *path)
{
	struct em_image img;
	struct em_read_opts ro;
	struct em_layout_geom g;
	struct em_sampler *s;
	em_read_opts_init(&ro);
	assert_int_equal(em_io_load(path, &ro, &img, NULL, NULL), EM_OK);
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_LATLONG, img.height), EM_OK);
	assert_int_equal(em_sampler_create(&s, &img, &g, true), EM_OK);
	return s;
}

static void render(const struct em_render_opts *o, const struct em_sampler *map,
		   const struct em_mesh *mesh, struct em_image *img)
{
	struct em_render *r;
	assert_int_equal(em_render_create(&r, o, map, mesh, NULL), EM_OK);
	assert_int_equal(em_render_image(r, img), EM_OK);
	em_render_free(r);
}

/* ---- mirror ---- */

/* Every pixel on the ball against R = I - 2 (N.I) N with N and I from
 * the camera's definition (render.h), not from its code; the rim, where a
 * pixel's footprint spans much of the sphere, is left out. */
static void check_mirror_view(double yaw, double pitch)
{
	enum { W = 65 }; /* odd: a pixel at the centre */
	struct em_sampler *map = direction_map(64);
	struct em_render_opts o;
	struct em_image img;
	em_render_opts_init(&o);
	o.view = view_of("ortho", yaw, pitch, W, W);
	render(&o, map, NULL, &img);
	double y = yaw * M_PI / 180, p = pitch * M_PI / 180, worst = 0;
	struct em_vec3 f = em_vec3(sin(y) * cos(p), sin(p), -cos(y) * cos(p));
	struct em_vec3 right = em_vec3(cos(y), 0, sin(y)), up = em_vec3_cross(right, f);
	int n = 0;
	for (int row = 0; row < W; row++)
		for (int col = 0; col < W; col++) {
			double X = 2 * (col + 0.5) / W - 1, Y = 1 - 2 * (row + 0.5) / W;
			if (X * X + Y * Y > 0.8)
				continue;
			double z = sqrt(1 - X * X - Y * Y);
			struct em_vec3 N = em_vec3_add(em_vec3_add(em_vec3_scale(right, X),
								   em_vec3_scale(up, Y)),
						       em_vec3_scale(f, -z));
			struct em_vec3 R = em_vec3_sub(f, em_vec3_scale(N, 2 * em_vec3_dot(N, f)));
			const float *px = em_image_at(&img, col, row);
			struct em_vec3 got = px_dir(px);
			worst = fmax(worst, angle_deg(got, R));
			n++;
		}
	/* the centre shows the direction behind the camera */
	const float *c = em_image_at(&img, W / 2, W / 2);
	struct em_vec3 centre = px_dir(c);
	print_message("view %g,%g: %d pixels, worst %.3f degrees, centre %.3f\n", yaw, pitch,
		      n, worst, angle_deg(centre, em_vec3_scale(f, -1)));
	assert_true(angle_deg(centre, em_vec3_scale(f, -1)) < 0.5);
	assert_true(worst < 2.0);
	em_image_release(&img);
	em_sampler_free(map);
}

static void mirror_ortho__direction_map__every_pixel_the_analytic_reflection(void **state)
{
	(void)state;
	check_mirror_view(0, 0);   /* the centre is +Z */
	check_mirror_view(90, 0);  /* looking at +X: the centre is -X */
	check_mirror_view(-30, 50);
}

/* ---- lambert ---- */

static void lambert__city__within_one_percent_of_brute_force(void **state)
{
	(void)state;
	enum { W = 24 };
	struct em_sampler *map = load_map(DATA "city_128x64_dwab.exr");
	const struct em_layout_geom *g = em_sampler_geom(map);
	const struct em_image *mi = em_sampler_image(map);
	struct em_render_opts o;
	struct em_image img;
	em_render_opts_init(&o);
	em_mat_parse("lambert", &o.mat);
	o.view = view_of("ortho", 20, 10, W, W);
	render(&o, map, NULL, &img);
	/* every texel with its direction and solid angle */
	size_t nt = (size_t)g->width * g->height;
	struct em_vec3 *dirs = malloc(nt * sizeof *dirs);
	double *sa = malloc(nt * sizeof *sa);
	bool *ok = malloc(nt * sizeof *ok);
	for (int row = 0; row < g->height; row++)
		em_layout_texel_row(g, 0, row, g->width, dirs + (size_t)row * g->width,
				    sa + (size_t)row * g->width, ok + (size_t)row * g->width);
	double worst = 0, sum = 0;
	int n = 0;
	for (int row = 0; row < W; row++)
		for (int col = 0; col < W; col++) {
			struct em_vec3 org, d;
			em_view_ray(&o.view, col + 0.5, row + 0.5, &org, &d);
			double b = em_vec3_dot(org, d), disc = b * b - (em_vec3_dot(org, org) - 1);
			if (disc < 0)
				continue;
			struct em_vec3 nrm = em_vec3_add(org, em_vec3_scale(d, -b - sqrt(disc)));
			double e[3] = { 0, 0, 0 };
			for (size_t t = 0; t < nt; t++) {
				double c = em_vec3_dot(nrm, dirs[t]);
				if (!ok[t] || c <= 0)
					continue;
				for (int k = 0; k < 3; k++)
					e[k] += (double)mi->px[4 * t + k] * c * sa[t] / M_PI;
			}
			const float *px = em_image_at(&img, col, row);
			for (int k = 0; k < 3; k++) {
				double rel = fabs((double)px[k] - e[k]) / e[k];
				worst = fmax(worst, rel);
				sum += rel;
			}
			n++;
		}
	print_message("lambert: %d pixels, mean %.3f%%, worst %.3f%%\n", n, 100 * sum / (3 * n),
		      100 * worst);
	assert_true(n > W * W / 2);
	assert_true(worst < 0.01);
	free(dirs);
	free(sa);
	free(ok);
	em_image_release(&img);
	em_sampler_free(map);
}

/* ---- GGX ---- */

static void one_radiance(const void *ctx, int n, const struct em_vec3 *dirs,
			 const float *fp, float *rgba, float *res)
{
	(void)ctx;
	(void)dirs;
	(void)fp;
	for (int i = 0; i < n; i++) {
		rgba[4 * i] = rgba[4 * i + 1] = rgba[4 * i + 2] = rgba[4 * i + 3] = 1.0f;
		if (res)
			res[i] = 0.0f;
	}
}

/* Under a sky of radiance 1 the split sum is exact: the prefiltered map
 * is 1 and the ball shows the directional albedo f0 x + y at n.v, which
 * the Monte Carlo reference (truth.c, another module's sampling of the
 * BRDF) estimates independently of the DFG table and its interpolation;
 * in absolute terms, as the DFG's accuracy is stated. */
static void ggx__uniform_sky__split_sum_equals_the_reference(void **state)
{
	(void)state;
	enum { W = 33 };
	struct em_layout_geom g;
	struct em_resample_opts ro;
	struct em_image sky, a, b;
	struct em_source src = { one_radiance, NULL };
	struct em_sampler *map;
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_LATLONG, 32), EM_OK);
	em_resample_opts_init(&ro);
	assert_int_equal(em_resample(&src, &g, &ro, &sky), EM_OK);
	assert_int_equal(em_sampler_create(&map, &sky, &g, true), EM_OK);
	const char *mats[] = { "ggx:0.1", "ggx:0.5", "ggx:1" };
	for (size_t m = 0; m < sizeof mats / sizeof *mats; m++) {
		struct em_render_opts o;
		em_render_opts_init(&o);
		em_mat_parse(mats[m], &o.mat);
		o.mat.color[0] = 0.04; /* a dielectric's F0, and a metal's */
		o.mat.color[2] = 0.9;
		o.view = view_of("ortho", 0, 0, W, W);
		render(&o, map, NULL, &a);
		o.light = EM_LIGHT_REFERENCE;
		o.spp = 4096;
		render(&o, map, NULL, &b);
		double worst = 0, sum = 0;
		int n = 0;
		for (int row = 0; row < W; row++)
			for (int col = 0; col < W; col++) {
				double X = 2 * (col + 0.5) / W - 1, Y = 1 - 2 * (row + 0.5) / W;
				if (X * X + Y * Y > 0.9) /* n.v > 0.3 */
					continue;
				const float *p = em_image_at(&a, col, row), *q = em_image_at(&b, col, row);
				for (int k = 0; k < 3; k++, n++) {
					worst = fmax(worst, fabs((double)p[k] - (double)q[k]));
					sum += (double)p[k] - (double)q[k];
				}
			}
		print_message("%s uniform sky: mean %+.5f, worst %.4f off the reference\n", mats[m],
			      sum / n, worst);
		/* the mean: the DFG's own 2e-3 (dfg.h, a brute-force quadrature
		 * agrees: 0.9121 at n.v 0.954, roughness 0.5); the worst pixel
		 * also the reference's noise (4096 samples, weights F G2 / G1:
		 * a standard deviation up to some 0.005) */
		assert_true(fabs(sum / n) < 2e-3);
		assert_true(worst < 0.025);
		em_image_release(&a);
		em_image_release(&b);
	}
	em_sampler_free(map);
}

/* ---- the mesh path ---- */

/* A UV sphere of radius 3 around (1, 2, 3) with vertex normals, as OBJ. */
static void write_ball_obj(const char *path)
{
	enum { NU = 96, NV = 48 };
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	for (int j = 0; j <= NV; j++)
		for (int i = 0; i < NU; i++) {
			double th = M_PI * j / NV, ph = 2 * M_PI * i / NU;
			double x = sin(th) * cos(ph), y = cos(th), z = sin(th) * sin(ph);
			fprintf(f, "v %.9f %.9f %.9f\nvn %.9f %.9f %.9f\n", 1 + 3 * x, 2 + 3 * y,
				3 + 3 * z, x, y, z);
		}
	for (int j = 0; j < NV; j++)
		for (int i = 0; i < NU; i++) {
			int a = j * NU + i + 1, b = j * NU + (i + 1) % NU + 1;
			int c = a + NU, d = b + NU;
			fprintf(f, "f %d//%d %d//%d %d//%d\nf %d//%d %d//%d %d//%d\n", a, a, c, c, d,
				d, a, a, d, d, b, b);
		}
	fclose(f);
}

static void mesh__tessellated_ball__matches_the_analytic_ball(void **state)
{
	(void)state;
	enum { W = 48 };
	char path[] = "/tmp/envmap-test-render-XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	close(fd);
	write_ball_obj(path);
	struct em_mesh mesh;
	assert_int_equal(em_obj_load(path, NULL, &mesh, NULL), EM_OK);
	unlink(path);
	struct em_sampler *map = direction_map(32);
	struct em_render_opts o;
	struct em_image a, b;
	em_render_opts_init(&o);
	o.view = view_of("persp:40", 40, 20, W, W);
	render(&o, map, NULL, &a);
	render(&o, map, &mesh, &b);
	double worst = 0;
	int n = 0;
	for (int row = 0; row < W; row++)
		for (int col = 0; col < W; col++) {
			struct em_vec3 org, d;
			em_view_ray(&o.view, col + 0.5, row + 0.5, &org, &d);
			double t = -em_vec3_dot(org, d);
			/* inside 0.85 of the silhouette: the facets' edge differs */
			if (em_vec3_len(em_vec3_add(org, em_vec3_scale(d, t))) > 0.85)
				continue;
			const float *p = em_image_at(&a, col, row), *q = em_image_at(&b, col, row);
			struct em_vec3 u = px_dir(p);
			struct em_vec3 v = px_dir(q);
			worst = fmax(worst, angle_deg(u, v));
			n++;
		}
	print_message("mesh ball: %d pixels, worst %.3f degrees\n", n, worst);
	assert_true(n > 0 && worst < 2.0);
	em_image_release(&a);
	em_image_release(&b);
	em_sampler_free(map);
	em_mesh_release(&mesh);
}

/* ---- the proxy ---- */

static void parallax__box__looks_up_from_the_probe_to_the_exit_point(void **state)
{
	(void)state;
	struct em_render r;
	memset(&r, 0, sizeof r);
	em_render_opts_init(&r.o);
	r.o.proxy = true;
	for (int k = 0; k < 3; k++) {
		r.o.box_min[k] = -1;
		r.o.box_max[k] = 2;
	}
	r.o.origin = em_vec3(0.5, 0, 0);
	/* from (0, 0, 0) along +Y: leaves at (0, 2, 0); seen from the probe */
	struct em_vec3 d = em_render_parallax(&r, em_vec3(0, 0, 0), em_vec3(0, 1, 0));
	assert_true(angle_deg(d, em_vec3(-0.5, 2, 0)) < 1e-9);
	/* along -X, -Z: the -X wall first, at (-1, 0, -1) */
	struct em_vec3 m = em_vec3(-1, 0, -1);
	em_vec3_normalize(&m);
	d = em_render_parallax(&r, em_vec3(0, 0, 0), m);
	assert_true(angle_deg(d, em_vec3(-1.5, 0, -1)) < 1e-9);
	/* a point outside the box: no correction */
	d = em_render_parallax(&r, em_vec3(5, 0, 0), m);
	assert_true(angle_deg(d, m) < 1e-12);
	r.o.proxy = false;
	d = em_render_parallax(&r, em_vec3(0, 0, 0), em_vec3(0, 1, 0));
	assert_true(angle_deg(d, em_vec3(0, 1, 0)) < 1e-12);
}

/* ---- threads ---- */

static void render__same_bits_with_any_thread_count(void **state)
{
	(void)state;
	struct em_sampler *map = load_map(DATA "city_128x64_dwab.exr");
	const char *mats[] = { "mirror", "ggx:0.3", "lambert" };
	for (size_t m = 0; m < sizeof mats / sizeof *mats; m++) {
		struct em_render_opts o;
		struct em_image a, b;
		em_render_opts_init(&o);
		em_mat_parse(mats[m], &o.mat);
		o.view = view_of("persp:50", 10, 5, 40, 30);
		omp_set_num_threads(1);
		render(&o, map, NULL, &a);
		omp_set_num_threads(2);
		render(&o, map, NULL, &b);
		assert_memory_equal(a.px, b.px, (size_t)a.width * a.height * 16);
		em_image_release(&a);
		em_image_release(&b);
	}
	em_sampler_free(map);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(camera__default_view__looks_along_minus_z_with_x_right_y_up),
		cmocka_unit_test(camera__yaw_90_looks_at_plus_x_pitch_90_up),
		cmocka_unit_test(camera__framing__ball_touches_top_edge),
		cmocka_unit_test(camera_parse__fov_outside_0_180__range),
		cmocka_unit_test(mirror_ortho__direction_map__every_pixel_the_analytic_reflection),
		cmocka_unit_test(lambert__city__within_one_percent_of_brute_force),
		cmocka_unit_test(ggx__uniform_sky__split_sum_equals_the_reference),
		cmocka_unit_test(mesh__tessellated_ball__matches_the_analytic_ball),
		cmocka_unit_test(parallax__box__looks_up_from_the_probe_to_the_exit_point),
		cmocka_unit_test(render__same_bits_with_any_thread_count),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
