/* test_bake.c: the baker's options (defaults, ranges, what it hands the
 * sample driver), its texture warnings in a struct em_diag, its ray
 * counters through the const source context, and the record of a bake
 * (em_bake_meta). */
#include <omp.h>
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
	o.spp = 1 << 20; /* any count up to 2^20: no k x k rule */
	o.max_bounces = 1;
	assert_int_equal(em_bake_opts_check(&o, NULL), EM_OK);
	o.spp = 65;
	assert_int_equal(em_bake_opts_check(&o, NULL), EM_OK);
	o.spp = (1 << 20) + 1;
	em_diag_init(&d);
	assert_int_equal(em_bake_opts_check(&o, &d), EM_ERR_RANGE);
	assert_string_equal(d.error.text, "spp 1048577 out of range 1..1048576");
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

/* A baker of s with o (which must succeed) and its driver options. */
static struct em_bake *create(const struct scene *s, const struct em_bake_opts *o,
			      struct em_progressive_opts *po)
{
	struct em_bake *b;
	assert_int_equal(em_bake_create(&b, &s->mesh, o, NULL), EM_OK);
	em_bake_progressive_opts(b, po);
	return b;
}

/* The driver's options: the shade's spp, the seed, the centre alone for
 * 1 spp; the origin in the middle of the bounds unless given. */
static void bake_progressive_opts__defaults_resolved(void **state)
{
	(void)state;
	static struct scene s;
	load(&s, 0, "");
	struct em_bake_opts o;
	em_bake_opts_init(&o);
	struct em_progressive_opts po;
	struct em_bake *b = create(&s, &o, &po);
	assert_int_equal(po.spp, 16);
	assert_true(po.seed == 1 && po.first == 0 && !po.centre);
	assert_true(po.scale == 1.0f && po.noise == 0 && po.seconds == 0);
	struct em_vec3 c = em_bake_origin(b);
	assert_true(c.x == 0.0 && c.y == 0.0 && c.z == -1.0); /* the quad's centre */
	em_bake_free(b);
	o.shade = EM_SHADE_ALBEDO;
	o.seed = 0;
	o.origin = em_vec3(0.25, 0.5, 2);
	o.origin_set = true;
	b = create(&s, &o, &po);
	assert_int_equal(po.spp, 4);
	assert_true(po.seed == 0);
	c = em_bake_origin(b);
	assert_true(c.x == 0.25 && c.y == 0.5 && c.z == 2.0);
	em_bake_free(b);
	o.spp = 5;
	b = create(&s, &o, &po);
	assert_int_equal(po.spp, 5);
	em_bake_free(b);
	o.spp = 1;
	b = create(&s, &o, &po);
	assert_true(po.spp == 1 && po.centre);
	em_bake_free(b);
	unload(&s);
}

/* Tracing through the const source context counts its rays: on a cube
 * layout every sample has a direction, so the primary rays are exactly
 * 6 faces x 4 x 4 texels x 5 samples (spp 5: five, not the 3 x 3 of the
 * old square rule). */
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
	struct em_progressive_opts po;
	struct em_bake *b = create(&s, &o, &po);
	struct em_keyed_source src;
	em_bake_source(b, &src);
	struct em_layout_geom g;
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_HCROSS, 4), EM_OK);
	assert_true(em_progressive_total(&g, &po) == 6 * 16 * 5);
	struct em_image img;
	struct em_progressive_stats st;
	memset(&st, 0, sizeof st);
	assert_int_equal(em_image_init(&img, g.width, g.height, 0), EM_OK);
	assert_int_equal(em_progressive_rows(&src, &g, &po, 0, g.height, img.px, NULL, &st),
			 EM_OK);
	assert_true(em_bake_primary_rays(b) == 6 * 16 * 5);
	assert_true(em_bake_rays(b) == 6 * 16 * 5); /* albedo: no bounces */
	assert_true(st.samples == 6 * 16 * 5);
	em_image_release(&img);
	em_bake_free(b);
	unload(&s);
}

/* A path bake into a sphere map of size 16 with po. */
static void bake_rows(struct em_bake *b, const struct em_progressive_opts *po, float *px)
{
	struct em_keyed_source src;
	struct em_layout_geom g;
	struct em_progressive_stats st;
	memset(&st, 0, sizeof st);
	em_bake_source(b, &src);
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_SPHERE, 16), EM_OK);
	assert_int_equal(em_progressive_rows(&src, &g, po, 0, g.height, px, NULL, &st), EM_OK);
}

/* Path tracing: one thread or two give the same bits; 2 and 3 shards
 * combined give the one run within 1e-5 relative (a sphere map, whose
 * rim texels lose samples off the disc). */
static void bake_path__threads_and_shards__one_run(void **state)
{
	(void)state;
	static struct scene s;
	load(&s, 0, "");
	struct em_bake_opts o;
	em_bake_opts_init(&o);
	o.origin = em_vec3(0, 0, 0);
	o.origin_set = true;
	o.background[0] = o.background[1] = o.background[2] = 0.5f;
	o.spp = 12;
	struct em_progressive_opts po;
	struct em_bake *b = create(&s, &o, &po);
	struct em_layout_geom g;
	assert_int_equal(em_layout_geom_init(&g, EM_LAYOUT_SPHERE, 16), EM_OK);
	size_t nf = 4 * (size_t)g.width * g.height;
	float *one = calloc(nf, sizeof *one), *two = calloc(nf, sizeof *two);
	float *part[3] = { calloc(nf, sizeof(float)), calloc(nf, sizeof(float)),
			   calloc(nf, sizeof(float)) };
	assert_non_null(one);
	assert_non_null(two);
	omp_set_num_threads(1);
	bake_rows(b, &po, one);
	omp_set_num_threads(2);
	bake_rows(b, &po, two);
	assert_memory_equal(one, two, nf * sizeof *one);
	for (uint32_t n = 2; n <= 3; n++) {
		uint32_t first[3], count[3];
		struct em_progressive_opts ps = po;
		for (uint32_t k = 0; k < n; k++) {
			assert_non_null(part[k]);
			first[k] = 12 * k / n;
			count[k] = 12 * (k + 1) / n - first[k];
			ps.first = first[k];
			ps.spp = count[k];
			bake_rows(b, &ps, part[k]);
		}
		em_progressive_combine(&g, &po, (int)n, first, count,
				       (const float *const *)part, two);
		double worst = 0;
		for (size_t i = 0; i < nf; i++)
			if (one[i] != 0)
				worst = fmax(worst, fabs((double)two[i] / (double)one[i] - 1));
			else
				assert_true(two[i] == 0);
		assert_true(worst <= 1e-5);
	}
	for (int k = 0; k < 3; k++)
		free(part[k]);
	free(one);
	free(two);
	em_bake_free(b);
	unload(&s);
}

/* The record: text round trip, the keys a merge compares, bad words. */
static void bake_meta__parse_format_mismatch(void **state)
{
	(void)state;
	struct em_bake_meta a, b;
	struct em_diag d;
	const char *text = "shard=1/2 samples=0+8 spp=16 layout=latlong size=64 scene=00ab";
	assert_int_equal(em_bake_meta_parse(text, &a, NULL), EM_OK);
	assert_int_equal(a.n, 6);
	assert_string_equal(em_bake_meta_get(&a, "layout"), "latlong");
	assert_null(em_bake_meta_get(&a, "seed"));
	char buf[256];
	assert_int_equal(em_bake_meta_format(&a, buf, sizeof buf), strlen(text));
	assert_string_equal(buf, text);
	b = a;
	assert_int_equal(em_bake_meta_set(&b, "shard", "%d/%d", 2, 2), EM_OK);
	assert_int_equal(em_bake_meta_set(&b, "samples", "8+8"), EM_OK);
	assert_null(em_bake_meta_mismatch(&a, &b)); /* only the range differs */
	assert_int_equal(em_bake_meta_set(&b, "size", "32"), EM_OK);
	assert_string_equal(em_bake_meta_mismatch(&a, &b), "size");
	b = a;
	assert_int_equal(em_bake_meta_set(&b, "seed", "2"), EM_OK);
	assert_string_equal(em_bake_meta_mismatch(&a, &b), "seed"); /* only in b */
	static const struct {
		const char *text, *why;
	} bad[] = {
		{ "spp", "word 1: no '='" },
		{ "=3", "word 1: no key" },
		{ "a=1 b=", "word 2: no value" },
		{ "a=1  b=2", "word 2: no key" },
		{ "a=1 A=2", "word 2: no key" },
		{ "a=1 a=2", "word 2: 'a' twice" },
		{ "a=1\tb=2", "word 1: bad character" },
		{ "a=1 ", "word 1: bad character" },
	};
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		em_diag_init(&d);
		assert_int_equal(em_bake_meta_parse(bad[i].text, &a, &d), EM_ERR_FORMAT);
		assert_string_equal(d.error.text, bad[i].why);
	}
}

/* The baker's part of the record: the scene's hash follows its content,
 * not its path. */
static void bake_describe__scene_hash_follows_content(void **state)
{
	(void)state;
	static struct scene s1, s2;
	load(&s1, 0, "");
	load(&s2, 0, "");
	struct em_bake_opts o;
	em_bake_opts_init(&o);
	struct em_progressive_opts po;
	struct em_bake *b1 = create(&s1, &o, &po), *b2 = create(&s2, &o, &po);
	struct em_bake_meta m1, m2;
	em_bake_meta_init(&m1);
	em_bake_meta_init(&m2);
	assert_int_equal(em_bake_describe(b1, &m1), EM_OK);
	assert_int_equal(em_bake_describe(b2, &m2), EM_OK);
	assert_null(em_bake_meta_mismatch(&m1, &m2)); /* other directories */
	assert_string_equal(em_bake_meta_get(&m1, "shade"), "path");
	assert_string_equal(em_bake_meta_get(&m1, "origin"), "0,0,-1");
	assert_string_equal(em_bake_meta_get(&m1, "background"), "0,0,0");
	em_bake_free(b2);
	s2.mesh.pos[0] += 0.5f; /* one vertex moved */
	b2 = create(&s2, &o, &po);
	em_bake_meta_init(&m2);
	assert_int_equal(em_bake_describe(b2, &m2), EM_OK);
	assert_string_equal(em_bake_meta_mismatch(&m1, &m2), "scene");
	em_bake_free(b1);
	em_bake_free(b2);
	unload(&s1);
	unload(&s2);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(bake_opts_init__the_documented_defaults),
		cmocka_unit_test(bake_opts_check__ranges__the_rule_in_the_diag),
		cmocka_unit_test(bake_create__missing_textures__warnings_with_their_path),
		cmocka_unit_test(bake_create__bad_options__refused_with_the_rule),
		cmocka_unit_test(bake_progressive_opts__defaults_resolved),
		cmocka_unit_test(bake_source__counts_rays_through_const_ctx),
		cmocka_unit_test(bake_path__threads_and_shards__one_run),
		cmocka_unit_test(bake_meta__parse_format_mismatch),
		cmocka_unit_test(bake_describe__scene_hash_follows_content),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
