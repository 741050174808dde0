/* test_light.c: the light sampler (src/scene/light.h): its pdf integrates
 * to 1 over the triangle (a midpoint quadrature of the solid angle),
 * samples lie on the triangle with the pdf the hit path computes, the
 * irradiance it estimates next to and away from a triangle is Lambert's
 * polygon form factor, and a bake's lights are picked by power; the
 * closed form and the hit weights of the lights next to a point. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_util.h"

#include "../src/scene/light.h"
#include "light_fixtures.h"
#include "envmap/bake.h"
#include "envmap/obj.h"
#include "envmap/qmc.h"


/* Where the sampler is tested: next to the triangle (by direction), over
 * a vertex and almost in its plane beside it (by direction), farther
 * than its longest edge, below and off to a side (by area), and nearly
 * surrounded (by area: above EM_LIGHT_SPHERICAL_MAX). */
static const struct em_vec3 points[] = {
	{ 0.3, 0.3, 0.05 }, { 0, 0, 0.3 }, { 1.2, 0.5, 0.02 }, { 0.2, 0.4, -2 }, { 2, 2, 1.5 },
	{ 0.3, 0.3, 0.001 },
};
enum { NPOINTS = sizeof points / sizeof *points };
/* The last is left out of the irradiance test: by area, 1 mm from the
 * plane, the estimate is unbiased but needs far more than 4096 samples. */
enum { NLAMBERT = NPOINTS - 1 };

/* The receivers' normals the cosine-following sampler is tested with at
 * point k: none (uniform by solid angle), facing the triangle straight
 * and tilted, and one that leaves part of it below the horizon. */
enum { NNORMALS = 4 };
static struct em_vec3 normal_at(int k, int j)
{
	static const struct em_vec3 n[NNORMALS] = { { 0, 0, 0 }, { 0, 0, -1 }, { 0.3, -0.2, -1 },
						    { 1, 0.2, -0.3 } };
	struct em_vec3 nn = n[j];
	if (j == 0)
		return nn;
	em_vec3_unit(&nn);
	return points[k].z < 0 ? em_vec3_scale(nn, -1.0) : nn; /* face the triangle */
}


/* The integral over the triangle of pdf(q) |cos| / d^2 dA (the pdf carried
 * from solid angle to area): the midpoint rule on n^2 sub-triangles. */
static double pdf_integral(struct em_vec3 p, struct em_vec3 nrm_p, const struct em_vec3 v[3], int n)
{
	struct em_vec3 nrm = em_vec3_cross(em_vec3_sub(v[1], v[0]), em_vec3_sub(v[2], v[0]));
	double area = 0.5 * em_vec3_len(nrm), sum = 0;
	em_vec3_unit(&nrm);
	struct em_light_tri t;
	em_light_tri_prepare(v, &t);
	for (int i = 0; i < n; i++)
		for (int j = 0; i + j < n; j++)
			for (int up = 0; up < 2 && i + j + up < n; up++) {
				/* the upright sub-triangle's centroid, or the inverted one's */
				double b1 = (i + (up ? 2.0 : 1.0) / 3) / n;
				double b2 = (j + (up ? 2.0 : 1.0) / 3) / n;
				struct em_vec3 q = bary_point(v, b1, b2), d = em_vec3_sub(q, p);
				double d2 = em_vec3_dot(d, d);
				double cosl = fabs(em_vec3_dot(nrm, d)) / sqrt(d2);
				sum += em_light_tri_pdf(p, nrm_p, &t, q) * cosl / d2;
			}
	return sum * area / ((double)n * n);
}

static void light_tri_pdf__midpoint_quadrature_over_the_triangle__integrates_to_one(void **state)
{
	(void)state;
	for (int k = 0; k < NPOINTS; k++)
		for (int j = 0; j < NNORMALS; j++) {
			double s = pdf_integral(points[k], normal_at(k, j), tri, 1000);
			if (!(fabs(s - 1) < 1e-3))
				fail_msg("point %d, normal %d: the pdf integrates to %.6f", k, j, s);
		}
}

/* The integral is the solid angle times the pdf: a triangle sampled by
 * direction has the pdf 1 / (its solid angle), an independent check of
 * the solid-angle formula (a cube face from the cube's centre: 4 pi / 6,
 * two triangles of 2 pi / 6 each by symmetry). */
static void light_tri_pdf__cube_face_half__one_over_pi_over_3(void **state)
{
	(void)state;
	const struct em_vec3 half[3] = { { -1, -1, 1 }, { 1, -1, 1 }, { 1, 1, 1 } };
	struct em_vec3 o = em_vec3(0, 0, 0);
	struct em_light_tri t;
	em_light_tri_prepare(half, &t);
	/* the face is 1 from the centre and its edges 2 long: by direction */
	assert_near(em_light_tri_pdf(o, em_vec3(0, 0, 0), &t, em_vec3(0.5, 0, 1)), 3 / EM_PI, 1e-12);
}

static void light_tri_sample__points__on_the_triangle_with_the_hit_pdf(void **state)
{
	(void)state;
	struct em_light_tri t;
	em_light_tri_prepare(tri, &t);
	for (int k = 0; k < NPOINTS; k++)
		for (int j = 0; j < NNORMALS; j++)
			for (uint32_t i = 0; i < 1024; i++) {
				double u[2], bary[2], pdf;
				struct em_vec3 n = normal_at(k, j);
				em_qmc_2d((uint64_t)k, i, 0, u);
				assert_true(em_light_tri_sample(points[k], n, &t, u, bary, &pdf));
				assert_true(bary[0] >= 0 && bary[1] >= 0 &&
					    bary[0] + bary[1] <= 1 + 1e-12);
				struct em_vec3 q = bary_point(tri, bary[0], bary[1]);
				double want = em_light_tri_pdf(points[k], n, &t, q);
				if (!(fabs(pdf - want) <= 1e-6 * want))
					fail_msg("point %d normal %d sample %u: pdf %g, the hit path's %g",
						 k, j, i, pdf, want);
			}
}

/* Slivers, points by an edge, a vertex or in the plane: every sample is
 * refused or on the triangle with a finite pdf, the hit path's. */
static void light_tri_sample__awkward_triangles_and_points__finite_or_refused(void **state)
{
	(void)state;
	uint64_t z = 7;
	int taken = 0;
	for (int t = 0; t < 2000; t++) {
		double r[12];
		for (int k = 0; k < 12; k++)
			r[k] = lcg01(&z) * 2 - 1;
		struct em_vec3 v[3] = { { r[0], r[1], r[2] }, { r[3], r[4], r[5] }, { r[6], r[7], r[8] } };
		if (t % 4 == 1) /* a sliver */
			v[2] = em_vec3_add(bary_point(v, 0.5, 0), em_vec3_scale(em_vec3(r[9], r[10], r[11]), 1e-7));
		struct em_vec3 p = em_vec3(r[9], r[10], r[11]);
		if (t % 4 == 2) /* by an edge */
			p = em_vec3_add(bary_point(v, 0.5, 0), em_vec3_scale(p, 1e-6));
		if (t % 4 == 3) /* in the plane */
			p = bary_point(v, 1.5 + r[9], r[10]);
		struct em_light_tri lt;
		em_light_tri_prepare(v, &lt);
		/* half the time a random normal: the cosine-following sampler */
		struct em_vec3 n = t % 8 < 4 ? em_vec3(0, 0, 0) : em_vec3(r[2], r[6], r[10]);
		if (!em_vec3_unit(&n))
			n = em_vec3(0, 0, 0);
		for (uint32_t i = 0; i < 16; i++) {
			double u[2], bary[2] = { -1, -1 }, pdf = -1;
			em_qmc_2d((uint64_t)t, i, 0, u);
			if (!em_light_tri_sample(p, n, &lt, u, bary, &pdf))
				continue;
			taken++;
			assert_true(bary[0] >= 0 && bary[1] >= 0 && bary[0] + bary[1] <= 1 + 1e-12);
			assert_true(isfinite(pdf) && pdf > 0);
			double want = em_light_tri_pdf(p, n, &lt, bary_point(v, bary[0], bary[1]));
			/* with a normal, the hit path inverts the warp: ill-conditioned
			 * for a sliver or a point by an edge, so there only finite */
			bool plain = (n.x == 0 && n.y == 0 && n.z == 0) || t % 4 == 0 || t % 4 == 3;
			if (!(fabs(pdf - want) <= 1e-6 * want || (!plain && isfinite(want))))
				fail_msg("case %d (kind %d) sample %u: pdf %g, the hit path's %g", t,
					 t % 4, i, pdf, want);
		}
	}
	assert_true(taken > 2000 * 16 / 2);
}


/* The same estimated from N samples of the light sampler. */
static double estimate(struct em_vec3 p, struct em_vec3 n, const struct em_vec3 v[3],
		       uint32_t count)
{
	double sum = 0;
	struct em_light_tri t;
	em_light_tri_prepare(v, &t);
	for (uint32_t i = 0; i < count; i++) {
		double u[2], bary[2], pdf;
		em_qmc_2d(3, i, 0, u);
		if (!em_light_tri_sample(p, n, &t, u, bary, &pdf))
			continue;
		struct em_vec3 w = em_vec3_sub(bary_point(v, bary[0], bary[1]), p);
		em_vec3_unit(&w);
		double c = em_vec3_dot(n, w);
		sum += c > 0 ? c / pdf : 0;
	}
	return sum / count;
}

static void light_tri_sample__irradiance_near_a_triangle__lambert_form_factor(void **state)
{
	(void)state;
	/* receivers facing the triangle, straight and tilted (normal_at's 1
	 * and 2), where it stays above their horizon */
	for (int k = 0; k < NLAMBERT; k++)
		for (int j = 0; j < 2; j++) {
			struct em_vec3 nn = normal_at(k, j + 1), p = points[k];
			bool above = true; /* the whole triangle above its horizon */
			for (int i = 0; i < 3; i++)
				above = above && em_vec3_dot(nn, em_vec3_sub(tri[i], p)) > 0;
			if (!above)
				continue;
			double want = lambert(p, nn, tri), got = estimate(p, nn, tri, 4096);
			if (!(fabs(got - want) <= 0.01 * want))
				fail_msg("point %d, normal %d: E %.6f, Lambert %.6f", k, j, got, want);
		}
}

/* The closed form: Lambert's formula where the point is near the
 * triangle and sees it wholly above both of its planes, 0 where it does
 * not (a vertex below the horizon, far, or a geometric normal that puts a
 * vertex behind it). */
static void light_tri_psa__close_and_above__lambert_else_zero(void **state)
{
	(void)state;
	struct em_light_tri t;
	em_light_tri_prepare(tri, &t);
	int closed = 0;
	for (int k = 0; k < NPOINTS; k++)
		for (int j = 1; j < NNORMALS; j++) {
			struct em_vec3 p = points[k], n = normal_at(k, j);
			bool above = true;
			for (int i = 0; i < 3; i++)
				above = above && em_vec3_dot(n, em_vec3_sub(tri[i], p)) > 0;
			/* nearer the plane than the longest edge, sqrt 2 */
			bool is_near = fabs(p.z) < sqrt(2);
			double got = em_light_tri_psa(p, n, em_vec3(0, 0, 0), &t);
			double want = above && is_near ? lambert(p, n, tri) : 0;
			if (!(fabs(got - want) <= 1e-12 * (want > 1 ? want : 1)))
				fail_msg("point %d, normal %d: %.15g, want %.15g", k, j, got, want);
			closed += want > 0;
			/* a geometric normal tilted so that a vertex is behind it */
			struct em_vec3 ng = em_vec3_sub(em_vec3_scale(n, 1e-3),
							em_vec3_sub(tri[1], p));
			assert_true(em_light_tri_psa(p, n, ng, &t) == 0);
		}
	assert_true(closed >= 4);
}

/* ---- a bake's lights ---- */

/* Two emitting triangles, the second of 3 times the power (half the area,
 * 6 times the radiance), and a wall that does not emit. */
static const char scene[] = "mtllib lights.mtl\n"
			    "v 0 2 0\nv 1 2 0\nv 0 2 1\nv 3 2 0\nv 4 2 0\nv 3 2 0.5\n"
			    "v 0 0 -1\nv 5 0 -1\nv 0 3 -1\n"
			    "usemtl dim\nf 1 2 3\nusemtl bright\nf 4 5 6\nusemtl wall\nf 7 8 9\n";
static const char mtl[] = "newmtl dim\nKd 0 0 0\nKe 1 1 1\n"
			  "newmtl bright\nKd 0 0 0\nKe 6 3 9\n"
			  "newmtl wall\nKd 0.5 0.5 0.5\n";

/* A bake of the scene text obj with the materials mtl, written into a
 * fresh directory *dir (removed by bake_done). */
struct test_bake {
	char dir[32], path[64];
	struct em_mesh m;
	struct em_bake *b;
};

static void bake_of(struct test_bake *t, const char *obj, const char *materials)
{
	snprintf(t->dir, sizeof t->dir, "/tmp/test_light_XXXXXX");
	assert_non_null(mkdtemp(t->dir));
	snprintf(t->path, sizeof t->path, "%s/lights.mtl", t->dir);
	FILE *f = fopen(t->path, "w");
	assert_non_null(f);
	fputs(materials, f);
	assert_int_equal(fclose(f), 0);
	struct em_bake_opts o;
	assert_int_equal(em_obj_parse_mem(obj, strlen(obj), "lights.obj", t->dir, NULL, &t->m, NULL),
			 EM_OK);
	em_bake_opts_init(&o);
	assert_int_equal(em_bake_create(&t->b, &t->m, &o, NULL), EM_OK);
}

static void bake_done(struct test_bake *t)
{
	em_bake_free(t->b);
	em_mesh_release(&t->m);
	remove(t->path);
	rmdir(t->dir);
}

static void light_sample__two_emitters__picked_by_power_with_the_hit_pdf(void **state)
{
	(void)state;
	struct test_bake t;
	bake_of(&t, scene, mtl);
	struct em_bake *b = t.b;
	assert_int_equal(em_bake_emitters(b), 2);
	struct em_vec3 p = em_vec3(1.5, 0.5, 0.2), up = em_vec3(0, 1, 0);
	int picks[2] = { 0, 0 };
	enum { COUNT = 4096 };
	for (uint32_t i = 0; i < COUNT; i++) {
		double u[3];
		em_qmc_2d(9, i, 0, u);
		u[2] = em_qmc_1d(9, i, 2);
		struct em_light_sample s;
		assert_true(em_light_sample(b, p, up, up, u[2], u, &s));
		/* both far from here: no closed form */
		assert_true(!s.closed && s.closed_form[0] == 0 && s.closed_form[2] == 0);
		assert_true(s.tri == 0 || s.tri == 1);
		picks[s.tri]++;
		assert_near(s.q.y, 2, 1e-12);
		double want = em_light_pdf(b, p, up, s.tri, s.q);
		assert_true(fabs(s.pdf - want) <= 1e-9 * want);
	}
	/* the powers are 0.5 * 1 and 0.25 * 6: a quarter and three quarters;
	 * a stratified pick has them to the sample */
	assert_int_equal(picks[0], COUNT / 4);
	assert_int_equal(picks[1], 3 * COUNT / 4);
	assert_true(em_light_pdf(b, p, up, 2, em_vec3(1, 1, -1)) == 0);
	/* a BSDF ray's hit weighs itself against the light sample's pdf */
	struct em_vec3 q = em_vec3(3.5, 2, 0.2);
	double pl = em_light_pdf(b, p, up, 1, q), pb = 0.2;
	assert_true(pl > 0);
	assert_near(em_light_hit_weight(b, p, up, up, 1, q, pb), pb * pb / (pb * pb + pl * pl), 1e-15);
	assert_true(em_light_hit_weight(b, p, up, up, 2, em_vec3(1, 1, -1), pb) == 1);
	bake_done(&t);
}

/* 10 cm under both, between them, facing them: both near (within two
 * longest edges of their centres), so the sum of their closed forms
 * (Lambert's formula times Ke) whatever is picked and drawn; the
 * shadow samples picked by each light's share of it (Ke summed over the
 * channels times its projected solid angle), in order, and drawn by the
 * cosine, with that pick in the pdf; and a BSDF ray that hits either
 * weighs nothing. */
static void light_sample__two_near_emitters__closed_form_picked_by_share(void **state)
{
	(void)state;
	struct test_bake t;
	bake_of(&t, scene, mtl);
	struct em_vec3 pc = em_vec3(2, 1.9, 0.25), up = em_vec3(0, 1, 0);
	const struct em_vec3 dim[3] = { { 0, 2, 0 }, { 1, 2, 0 }, { 0, 2, 1 } };
	const struct em_vec3 bright[3] = { { 3, 2, 0 }, { 4, 2, 0 }, { 3, 2, 0.5 } };
	const double ke_bright[3] = { 6, 3, 9 };
	double share0 = 3 * lambert(pc, up, dim), share1 = 18 * lambert(pc, up, bright);
	double p0 = share0 / (share0 + share1);
	enum { COUNT = 256 };
	int picks0 = 0;
	for (uint32_t i = 0; i < COUNT; i++) {
		double u[2];
		em_qmc_2d(5, i, 0, u);
		struct em_light_sample s;
		assert_true(em_light_sample(t.b, pc, up, up, (i + 0.5) / COUNT, u, &s));
		assert_int_equal(s.tri, (i + 0.5) / COUNT < p0 ? 0 : 1);
		picks0 += s.tri == 0;
		assert_true(s.closed);
		for (int k = 0; k < 3; k++)
			assert_near(s.closed_form[k],
				    lambert(pc, up, dim) + ke_bright[k] * lambert(pc, up, bright), 1e-12);
		/* drawn by the cosine exactly (pdf cos / psa) where it is seen
		 * large enough, roughly (the warp) where not */
		struct em_vec3 w = em_vec3_sub(s.q, pc);
		em_vec3_unit(&w);
		double psa = lambert(pc, up, s.tri ? bright : dim);
		struct em_light_tri lt;
		em_light_tri_prepare(s.tri ? bright : dim, &lt);
		double want = (s.tri ? 1 - p0 : p0) *
			      (psa >= EM_LIGHT_EXACT_PSA ? em_vec3_dot(up, w) / psa
							 : em_light_tri_pdf(pc, up, &lt, s.q));
		assert_true(fabs(s.pdf - want) <= 1e-6 * want);
		assert_true(em_light_hit_weight(t.b, pc, up, up, s.tri, s.q, 0.2) == 0);
	}
	/* the bright one is nearer and brighter: most of the closed form,
	 * most of the picks */
	assert_true(p0 > 0.01 && p0 < 0.5 && abs(picks0 - (int)(p0 * COUNT + 0.5)) <= 1);
	/* beyond two longest edges of the dim one's centre (and by its
	 * corner), only the bright one has its closed form */
	struct em_vec3 pf = em_vec3(3.2, 1.9, 0.2);
	double u[2] = { 0.5, 0.5 };
	struct em_light_sample s;
	assert_true(em_light_sample(t.b, pf, up, up, 0.1, u, &s));
	for (int k = 0; k < 3; k++)
		assert_near(s.closed_form[k], ke_bright[k] * lambert(pf, up, bright), 1e-12);
	assert_int_equal(s.tri, 0); /* the dim one, by power: the usual estimate */
	assert_false(s.closed);
	assert_true(em_light_hit_weight(t.b, pf, up, up, 0, s.q, 0.2) > 0);
	bake_done(&t);
}

/* Over random points, normals and geometric normals around the two
 * emitters, the sampler's closed light is exactly the one a BSDF hit
 * gives no weight (both ask one function); and both kinds occur. */
static void light_hit_weight__random_points_and_normals__zero_exactly_where_closed(void **state)
{
	(void)state;
	struct test_bake t;
	bake_of(&t, scene, mtl);
	uint64_t z = 11;
	int closed = 0, open = 0;
	for (int i = 0; i < 20000; i++) {
		double r[9];
		for (int k = 0; k < 9; k++)
			r[k] = lcg01(&z);
		struct em_vec3 p = em_vec3(5 * r[0] - 1, 2 + 1.5 * (r[1] - 0.5), 2 * r[2] - 0.5);
		struct em_vec3 n = em_vec3(r[3] - 0.5, p.y < 2 ? 1 : -1, r[4] - 0.5);
		struct em_vec3 ng = em_vec3(n.x + 0.6 * (r[5] - 0.5), n.y, n.z + 0.6 * (r[6] - 0.5));
		em_vec3_unit(&n);
		em_vec3_unit(&ng);
		double u[2] = { r[7], r[8] };
		struct em_light_sample s;
		if (!em_light_sample(t.b, p, n, ng, r[8], u, &s) || !(s.pdf > 0))
			continue;
		double w = em_light_hit_weight(t.b, p, n, ng, s.tri, s.q, 0.3);
		if (s.closed != (w == 0))
			fail_msg("p %g %g %g: closed %d, hit weight %g", p.x, p.y, p.z, s.closed, w);
		closed += s.closed;
		open += !s.closed;
	}
	assert_true(closed > 1000 && open > 1000);
	bake_done(&t);
}

/* The closed form is for scenes of at most EM_LIGHT_CLOSED_MAX emissive
 * triangles (each shading point sums it over all of them): with one more,
 * next to them the sampler has none and the hits are weighed by MIS. */
static void light_sample__closed_max_lights__closed_form_then_none(void **state)
{
	(void)state;
	for (int count = EM_LIGHT_CLOSED_MAX; count <= EM_LIGHT_CLOSED_MAX + 1; count++) {
		char obj[2048];
		int at = snprintf(obj, sizeof obj, "mtllib lights.mtl\nusemtl lamp\n");
		for (int i = 0; i < count; i++)
			at += snprintf(obj + at, sizeof obj - (size_t)at,
				       "v %d 2 0\nv %d.5 2 0\nv %d 2 0.5\nf -3 -2 -1\n", i, i, i);
		struct test_bake t;
		bake_of(&t, obj, "newmtl lamp\nKd 0 0 0\nKe 2 2 2\n");
		assert_int_equal(em_bake_emitters(t.b), count);
		struct em_vec3 p = em_vec3(0.2, 1.9, 0.2), up = em_vec3(0, 1, 0);
		double u[2] = { 0.3, 0.6 };
		struct em_light_sample s;
		assert_true(em_light_sample(t.b, p, up, up, 0.01, u, &s));
		assert_int_equal(s.tri, 0);
		double w = em_light_hit_weight(t.b, p, up, up, s.tri, s.q, 0.3);
		if (count <= EM_LIGHT_CLOSED_MAX) {
			assert_true(s.closed && s.closed_form[0] > 0 && w == 0);
		} else {
			assert_true(!s.closed && s.closed_form[0] == 0 && w > 0 && w < 1);
		}
		bake_done(&t);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(light_tri_pdf__midpoint_quadrature_over_the_triangle__integrates_to_one),
		cmocka_unit_test(light_tri_pdf__cube_face_half__one_over_pi_over_3),
		cmocka_unit_test(light_tri_sample__points__on_the_triangle_with_the_hit_pdf),
		cmocka_unit_test(light_tri_sample__awkward_triangles_and_points__finite_or_refused),
		cmocka_unit_test(light_tri_sample__irradiance_near_a_triangle__lambert_form_factor),
		cmocka_unit_test(light_tri_psa__close_and_above__lambert_else_zero),
		cmocka_unit_test(light_sample__two_emitters__picked_by_power_with_the_hit_pdf),
		cmocka_unit_test(light_sample__two_near_emitters__closed_form_picked_by_share),
		cmocka_unit_test(light_hit_weight__random_points_and_normals__zero_exactly_where_closed),
		cmocka_unit_test(light_sample__closed_max_lights__closed_form_then_none),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
