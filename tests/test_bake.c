/* test_bake.c: the baker's options (defaults, ranges, what it hands the
 * resampler), its texture warnings in a struct em_diag, and its ray
 * counters through the const source context. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_util.h"

#include "envmap/bake.h"
#include "envmap/obj.h"

static void bake_opts_init__the_documented_defaults(void **state)
{
	(void)state;
	struct em_bake_opts o;
	memset(&o, 0x5a, sizeof o);
	em_bake_opts_init(&o);
	assert_int_equal(o.shade, EM_SHADE_PATH);
	assert_int_equal(o.max_bounces, 64);
	assert_int_equal(o.rr_depth, 3);
	assert_true(o.seed == 1);
	assert_int_equal(o.spp, 0);
	assert_false(o.origin_set);
	assert_true(o.background[0] == 0.0f && o.background[1] == 0.0f &&
		    o.background[2] == 0.0f);
	assert_null(o.bg_map);
	assert_true(o.max_texels == 0);
	assert_int_equal(em_bake_opts_check(&o, NULL), EM_OK);
}

static void bake_opts_check__ranges__the_rule_in_the_diag(void **state)
{
	(void)state;
	struct em_bake_opts o;
	struct em_diag d;
	em_bake_opts_init(&o);
	o.spp = 64;
	o.max_bounces = 1;
	assert_int_equal(em_bake_opts_check(&o, NULL), EM_OK);
	o.spp = 65;
	em_diag_init(&d);
	assert_int_equal(em_bake_opts_check(&o, &d), EM_ERR_RANGE);
	assert_string_equal(d.error.text, "spp 65 out of range 1..64");
	assert_string_equal(d.error.file, "");
	o.spp = -1;
	assert_int_equal(em_bake_opts_check(&o, NULL), EM_ERR_RANGE);
	o.spp = 0;
	o.max_bounces = 0;
	assert_int_equal(em_bake_opts_check(&o, &d), EM_ERR_RANGE);
	assert_string_equal(d.error.text, "max-bounces 0 out of range 1..1024");
	o.max_bounces = 1025;
	assert_int_equal(em_bake_opts_check(&o, NULL), EM_ERR_RANGE);
	o.max_bounces = 64;
	o.rr_depth = -1;
	assert_int_equal(em_bake_opts_check(&o, &d), EM_ERR_RANGE);
	o.rr_depth = 8;
	o.shade = (enum em_shade)4;
	assert_int_equal(em_bake_opts_check(&o, &d), EM_ERR_INVALID);
	assert_string_equal(em_shade_name(EM_SHADE_DISTANCE), "distance");
	assert_string_equal(em_shade_name((enum em_shade)4), "?");
}

/* A room of one emissive quad and one textured quad per material name,
 * the texture paths given (NULL: none) written into dir. */
static void write_scene(const char *dir, int ntex, const char *tex_fmt)
{
	char path[512];
	snprintf(path, sizeof path, "%s/s.obj", dir);
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fprintf(f, "mtllib s.mtl\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n"
		   "vt 0 0\nvt 1 0\nvt 1 1\n");
	for (int i = 0; i < ntex; i++)
		fprintf(f, "usemtl m%d\nf 1/1 2/2 3/3\n", i);
	fprintf(f, "usemtl lamp\nf 1 3 4\n");
	assert_int_equal(fclose(f), 0);
	snprintf(path, sizeof path, "%s/s.mtl", dir);
	f = fopen(path, "w");
	assert_non_null(f);
	for (int i = 0; i < ntex; i++) {
		fprintf(f, "newmtl m%d\nKd 0.5 0.5 0.5\nmap_Kd ", i);
		fprintf(f, tex_fmt, i);
		fprintf(f, "\n");
	}
	fprintf(f, "newmtl lamp\nKe 1 1 1\n");
	assert_int_equal(fclose(f), 0);
}

struct scene {
	char dir[64];
	struct em_mesh mesh;
	struct em_diag d;
};

static void load(struct scene *s, int ntex, const char *tex_fmt)
{
	snprintf(s->dir, sizeof s->dir, "/tmp/test_bake_XXXXXX");
	assert_non_null(mkdtemp(s->dir));
	write_scene(s->dir, ntex, tex_fmt);
	char path[512];
	snprintf(path, sizeof path, "%s/s.obj", s->dir);
	em_diag_init(&s->d);
	assert_int_equal(em_obj_load(path, NULL, &s->mesh, &s->d), EM_OK);
	assert_int_equal(s->d.nwarn, 0);
}

static void unload(struct scene *s)
{
	char path[600];
	em_mesh_release(&s->mesh);
	snprintf(path, sizeof path, "%s/s.obj", s->dir);
	unlink(path);
	snprintf(path, sizeof path, "%s/s.mtl", s->dir);
	unlink(path);
	rmdir(s->dir);
}

static void bake_create__missing_textures__warnings_with_their_path(void **state)
{
	(void)state;
	static struct scene s;
	load(&s, 40, "nope%d.png");
	struct em_bake_opts o;
	em_bake_opts_init(&o);
	struct em_bake *b;
	assert_int_equal(em_bake_create(&b, &s.mesh, &o, &s.d), EM_OK);
	/* every one kept up to the cap, the rest counted (bake kept 16 and
	 * wrote the 17th onwards over the last) */
	assert_int_equal(s.d.nwarn, EM_DIAG_MAX);
	assert_int_equal(s.d.dropped, 40 - EM_DIAG_MAX);
	for (int i = 0; i < EM_DIAG_MAX; i++) {
		char want[600];
		snprintf(want, sizeof want, "%s/nope%d.png", s.dir, i);
		assert_string_equal(s.d.warn[i].file, want);
		assert_int_equal(s.d.warn[i].line, 0);
		assert_string_equal(s.d.warn[i].text,
				    "no such file or directory: using the plain colour");
	}
	assert_int_equal(em_bake_emitters(b), 1);
	em_bake_free(b);
	unload(&s);
}

static void bake_create__bad_options__refused_with_the_rule(void **state)
{
	(void)state;
	static struct scene s;
	load(&s, 0, "");
	struct em_bake_opts o;
	em_bake_opts_init(&o);
	o.max_bounces = 0;
	struct em_bake *b = (struct em_bake *)&o;
	assert_int_equal(em_bake_create(&b, &s.mesh, &o, &s.d), EM_ERR_RANGE);
	assert_null(b);
	assert_string_equal(s.d.error.text, "max-bounces 0 out of range 1..1024");
	unload(&s);
}

/* A baker of s with o (which must succeed) and its resampler options. */
static struct em_bake *create(const struct scene *s, const struct em_bake_opts *o,
			      struct em_resample_opts *ro)
{
	struct em_bake *b;
	assert_int_equal(em_bake_create(&b, &s->mesh, o, NULL), EM_OK);
	em_bake_resample_opts(b, ro);
	return b;
}

/* The resampler's options: the shade's spp, seed + 1, bilinear; the
 * origin in the middle of the bounds unless given. */
static void bake_resample_opts__defaults_resolved(void **state)
{
	(void)state;
	static struct scene s;
	load(&s, 0, "");
	struct em_bake_opts o;
	em_bake_opts_init(&o);
	struct em_resample_opts ro;
	struct em_bake *b = create(&s, &o, &ro);
	assert_int_equal(ro.spp, 16);
	assert_true(ro.seed == 2);
	assert_int_equal(ro.filter, EM_FILTER_BILINEAR);
	assert_true(ro.scale == 1.0f && ro.m[0][0] == 1.0 && ro.m[0][1] == 0.0);
	struct em_vec3 c = em_bake_origin(b);
	assert_true(c.x == 0.0 && c.y == 0.0 && c.z == -1.0); /* the quad's centre */
	em_bake_free(b);
	o.shade = EM_SHADE_ALBEDO;
	o.seed = 0;
	o.origin = em_vec3(0.25, 0.5, 2);
	o.origin_set = true;
	b = create(&s, &o, &ro);
	assert_int_equal(ro.spp, 4);
	assert_true(ro.seed == 1);
	c = em_bake_origin(b);
	assert_true(c.x == 0.25 && c.y == 0.5 && c.z == 2.0);
	em_bake_free(b);
	o.spp = 5;
	b = create(&s, &o, &ro);
	assert_int_equal(ro.spp, 5);
	em_bake_free(b);
	unload(&s);
}

/* Tracing through the const source context counts its rays: on a cube
 * layout every sub-sample has a direction, so the primary rays are
 * exactly 6 faces x 4 x 4 texels x 3 x 3 sub-samples (spp 5). */
static void bake_source__counts_rays_through_const_ctx(void **state)
{
	(void)state;
	static struct scene s;
	load(&s, 0, "");
	struct em_bake_opts o;
	em_bake_opts_init(&o);
	o.shade = EM_SHADE_ALBEDO;
	o.spp = 5;
	o.origin = em_vec3(0, 0, 1);
	o.origin_set = true;
	struct em_resample_opts ro;
	struct em_bake *b = create(&s, &o, &ro);
	struct em_source src;
	em_bake_source(b, &src);
	struct em_layout_geom g;
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_HCROSS, 4), EM_OK);
	assert_true(em_resample_sample_count(&g, &ro) == 6 * 16 * 9);
	struct em_image img;
	assert_int_equal(em_resample(&src, &g, &ro, &img), EM_OK);
	assert_true(em_bake_primary_rays(b) == 6 * 16 * 9);
	assert_true(em_bake_rays(b) == 6 * 16 * 9); /* albedo: no bounces */
	em_image_release(&img);
	em_bake_free(b);
	unload(&s);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(bake_opts_init__the_documented_defaults),
		cmocka_unit_test(bake_opts_check__ranges__the_rule_in_the_diag),
		cmocka_unit_test(bake_create__missing_textures__warnings_with_their_path),
		cmocka_unit_test(bake_create__bad_options__refused_with_the_rule),
		cmocka_unit_test(bake_resample_opts__defaults_resolved),
		cmocka_unit_test(bake_source__counts_rays_through_const_ctx),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
