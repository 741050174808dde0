/* cli_bake.c: `envmap bake`: ray-trace an OBJ scene from a point into an
 * environment map of any layout, through the same target enumeration as
 * convert (one code path for texel directions). */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "envmap/bake.h"
#include "envmap/clock.h"

enum { OPT_ORIGIN = 1, OPT_SPP, OPT_SEED, OPT_SHADE, OPT_BOUNCES, OPT_RR_DEPTH, OPT_BG,
       OPT_BG_FROM, OPT_PROGRESS };

static int run_bake(int argc, char **argv);

static const struct cli_opt bake_opts[] = {
	CLI_OPT_GROUP(cli_output_opts),
	{ "origin", 0, "X,Y,Z", "probe point (default: centre of the scene's bounds)",
	  OPT_ORIGIN, NULL },
	{ "shade", 0, "S", "path (default: path-traced radiance), albedo\n"
	  "(Kd times map_Kd, plus Ke), normal, distance", OPT_SHADE, NULL },
	{ "spp", 0, "N", "samples per texel, stratified (default 16 for\n"
	  "path, 4 otherwise; rounded up to a square)", OPT_SPP, NULL },
	{ "seed", 0, "N", "random seed (default 1); same bits with any threads",
	  OPT_SEED, NULL },
	{ "max-bounces", 0, "N", "a path ends after N bounces (default 64)", OPT_BOUNCES, NULL },
	{ "bounces", 0, "N", "the same as --max-bounces", OPT_BOUNCES, NULL },
	{ "rr-depth", 0, "N", "Russian roulette from bounce N on (default 3)", OPT_RR_DEPTH,
	  NULL },
	{ "background", 0, "R,G,B|MAP", "radiance of rays that escape (default 0,0,0),\n"
	  "or an environment map of any layout", OPT_BG, NULL },
	{ "background-from", 0, "LAYOUT", "the background map's layout", OPT_BG_FROM, NULL },
	{ "progress", 0, NULL, "progress on stderr even when it is not a terminal",
	  OPT_PROGRESS, NULL },
	CLI_OPT_GROUP(cli_opt_max_texels),
	CLI_OPT_GROUP(cli_opt_help),
	CLI_OPT_END,
};

const struct cli_command cli_cmd_bake = {
	.name = "bake",
	.summary = "ray-trace an OBJ scene from a point into an environment map",
	.usage = "SCENE.obj -o OUT --to LAYOUT [options]",
	.about = "Ray-trace an OBJ/MTL scene with Embree from a point into an environment\n"
		 "map: every texel of the output layout shoots stratified rays over its\n"
		 "footprint into the scene. --size defaults to face 256, or its\n"
		 "equivalent; --max-texels applies to textures and background maps.",
	.opts = bake_opts,
	.run = run_bake,
};

struct bake {
	struct cli_output out;
	const char *scene, *bg, *bg_from;
	struct em_bake_opts bo;
	struct em_read_opts rd;
	bool progress;
};

static int parse_triple(const char *cmd, const char *what, const char *arg,
			double v[3])
{
	int n = 0;
	const char *bad;
	if (cli_parse_numbers(arg, strlen(arg), v, 3, &n, &bad) != EM_OK || n != 3 ||
	    !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
		return cli_usage_error(cmd, "'%s': %s takes X,Y,Z", arg, what);
	return EM_EXIT_OK;
}

static int on_option(void *ctx, const struct cli_arg *a)
{
	struct bake *b = ctx;
	const char *arg = a->value;
	long v;
	double t[3];
	switch (a->id) {
	case CLI_POSITIONAL:
		if (b->scene)
			return cli_usage_error("bake", "'%s': bake takes one scene", arg);
		b->scene = arg;
		return EM_EXIT_OK;
	case OPT_ORIGIN:
		if (parse_triple("bake", "--origin", arg, t))
			return EM_EXIT_USAGE;
		b->bo.origin = em_vec3(t[0], t[1], t[2]);
		b->bo.origin_set = true;
		return EM_EXIT_OK;
	case OPT_SPP:
		if (cli_parse_long(arg, &v) != EM_OK || v < EM_BAKE_SPP_MIN ||
		    v > EM_BAKE_SPP_MAX)
			return cli_usage_error("bake", "'%s': spp must be %d..%d", arg,
					       EM_BAKE_SPP_MIN, EM_BAKE_SPP_MAX);
		b->bo.spp = (int)v;
		return EM_EXIT_OK;
	case OPT_SEED:
		if (cli_parse_long(arg, &v) != EM_OK || v < 0)
			return cli_usage_error("bake", "'%s': seed must be a whole "
					       "number >= 0", arg);
		b->bo.seed = (uint64_t)v;
		return EM_EXIT_OK;
	case OPT_SHADE:
		if (em_shade_parse(arg, &b->bo.shade) != EM_OK)
			return cli_usage_error("bake", "'%s': unknown shading (path, "
					       "albedo, normal, distance)", arg);
		return EM_EXIT_OK;
	case OPT_BOUNCES:
		if (cli_parse_long(arg, &v) != EM_OK || v < EM_BAKE_BOUNCES_MIN ||
		    v > EM_BAKE_BOUNCES_MAX)
			return cli_usage_error("bake", "'%s': max-bounces must be %d..%d", arg,
					       EM_BAKE_BOUNCES_MIN, EM_BAKE_BOUNCES_MAX);
		b->bo.max_bounces = (int)v;
		return EM_EXIT_OK;
	case OPT_RR_DEPTH:
		if (cli_parse_long(arg, &v) != EM_OK || v < EM_BAKE_RR_DEPTH_MIN ||
		    v > EM_BAKE_RR_DEPTH_MAX)
			return cli_usage_error("bake", "'%s': rr-depth must be %d..%d", arg,
					       EM_BAKE_RR_DEPTH_MIN, EM_BAKE_RR_DEPTH_MAX);
		b->bo.rr_depth = (int)v;
		return EM_EXIT_OK;
	case OPT_BG: b->bg = arg; return EM_EXIT_OK;
	case OPT_BG_FROM: b->bg_from = arg; return EM_EXIT_OK;
	case OPT_PROGRESS: b->progress = true; return EM_EXIT_OK;
	case CLI_ID_MAX_TEXELS:
		if (cli_parse_max_texels("bake", arg, &b->rd))
			return EM_EXIT_USAGE;
		b->bo.max_texels = b->rd.max_texels;
		return EM_EXIT_OK;
	}
	return cli_output_option(&b->out, "bake", a->id, arg);
}

/* Progress on stderr: a thread that looks at the ray counters. */
struct progress {
	const struct em_bake *bake;
	double total, t0;
	atomic_bool stop;
	pthread_t thread;
};

static void *progress_main(void *arg)
{
	struct progress *p = arg;
	while (!atomic_load(&p->stop)) {
		struct timespec ts = { 0, 250000000 };
		nanosleep(&ts, NULL);
		double done = (double)em_bake_primary_rays(p->bake) / p->total;
		double dt = em_clock_now() - p->t0, rate = (double)em_bake_rays(p->bake) / dt;
		double eta = done > 0 ? dt * (1 - done) / done : 0;
		fprintf(stderr, "\renvmap: bake: %3.0f%%  %.1f Mrays/s  ETA %.0f s   ",
			100 * fmin(done, 1.0), rate / 1e6, eta);
	}
	fputs("\n", stderr);
	return NULL;
}

static int load_background(struct bake *b, struct cli_map *map)
{
	double c[3];
	int n = 0;
	const char *bad;
	b->bo.bg_map = NULL;
	if (!b->bg)
		return EM_EXIT_OK;
	if (cli_parse_numbers(b->bg, strlen(b->bg), c, 3, &n, &bad) == EM_OK && n == 3) {
		for (int k = 0; k < 3; k++)
			b->bo.background[k] = (float)c[k];
		return EM_EXIT_OK;
	}
	map->quiet = b->out.quiet;
	map->face_names = b->out.face_names;
	int rc = cli_map_load(map, b->bg, b->bg_from, &b->rd, false);
	if (rc == EM_EXIT_OK)
		b->bo.bg_map = map->sampler;
	return rc;
}

static int run(struct bake *b)
{
	struct em_mesh mesh;
	struct em_diag diag;
	em_diag_init(&diag);
	double t0 = em_clock_now();
	enum em_err e = em_obj_load(b->scene, NULL, &mesh, &diag);
	cli_diag_warnings(&diag, b->out.quiet);
	if (e != EM_OK) {
		em_mesh_release(&mesh);
		return cli_diag_error(&diag, b->scene, e);
	}
	struct cli_map bgmap;
	memset(&bgmap, 0, sizeof bgmap);
	int rc = load_background(b, &bgmap);
	if (rc) {
		em_mesh_release(&mesh);
		return rc;
	}
	struct em_bake *bk;
	em_diag_init(&diag);
	e = em_bake_create(&bk, &mesh, &b->bo, &diag);
	cli_diag_warnings(&diag, b->out.quiet);
	if (e != EM_OK) {
		cli_map_release(&bgmap);
		em_mesh_release(&mesh);
		return cli_diag_error(&diag, b->scene, e);
	}
	if (!b->out.quiet) {
		struct em_vec3 o = em_bake_origin(bk);
		if (em_bake_backface_fraction(bk, 256) > 0.5)
			em_warn("'%s': the origin %g,%g,%g looks inside geometry (most rays "
				"hit back faces)", b->scene, o.x, o.y, o.z);
		bool black_bg = !b->bo.bg_map && b->bo.background[0] <= 0 &&
				b->bo.background[1] <= 0 && b->bo.background[2] <= 0;
		if (b->bo.shade == EM_SHADE_PATH && em_bake_emitters(bk) == 0 && black_bg)
			em_warn("'%s': no emissive material (Ke) and a black background: "
				"the map will be black (try --background or --shade albedo)",
				b->scene);
	}
	long size = b->out.size ? b->out.size : em_layout_size_for_face(b->out.to, 256);
	struct em_layout_geom g;
	if (em_layout_geom_init(&g, b->out.to, size) != EM_OK) {
		em_error("'%s': size %ld out of range for %s", b->scene, size,
			 em_layout_name(b->out.to));
		rc = EM_EXIT_FAIL;
		goto out;
	}
	struct em_resample_opts ro;
	em_bake_resample_opts(bk, &ro);
	ro.scale = b->out.scale;
	struct em_source src;
	em_bake_source(bk, &src);
	struct progress pr = { bk, 0, em_clock_now(), false, 0 };
	bool show = !b->out.quiet && (b->progress || isatty(STDERR_FILENO));
	/* the rays to come, for the percentage (a pass over the target, only
	 * when shown) */
	pr.total = show ? (double)em_resample_sample_count(&g, &ro) : 0.0;
	bool started = show && pthread_create(&pr.thread, NULL, progress_main, &pr) == 0;
	double t1 = em_clock_now(), resample_s;
	rc = cli_output_write(&b->out, b->out.path, &src, &g, &ro, &resample_s);
	if (started) {
		atomic_store(&pr.stop, true);
		pthread_join(pr.thread, NULL);
	}
	double t2 = em_clock_now();
	if (b->out.stats)
		fprintf(stderr, "envmap: stats: '%s' -> '%s' %dx%d, %d spp, %s: load %.3f s "
			"(BVH %.3f s, %zu emissive triangles), trace %.3f s, %llu rays, "
			"%.2f Mrays/s, total with writing %.3f s\n", b->scene, b->out.path,
			g.width, g.height, em_resample_subsamples(&ro),
			em_shade_name(b->bo.shade), t1 - t0, em_bake_build_seconds(bk),
			em_bake_emitters(bk), resample_s, (unsigned long long)em_bake_rays(bk),
			(double)em_bake_rays(bk) / resample_s / 1e6, t2 - t0);
out:
	em_bake_free(bk);
	cli_map_release(&bgmap);
	em_mesh_release(&mesh);
	return rc;
}

static int run_bake(int argc, char **argv)
{
	struct bake b;
	memset(&b, 0, sizeof b);
	cli_output_init(&b.out);
	em_bake_opts_init(&b.bo);
	em_read_opts_init(&b.rd);
	enum cli_parsed st = cli_parse(&cli_cmd_bake, argc, argv, on_option, &b);
	if (st != CLI_RUN)
		return cli_parsed_exit(st);
	if (!b.scene)
		return cli_usage_error("bake", "bake: no scene given");
	int rc = cli_output_check(&b.out, "bake", 1);
	if (rc)
		return rc;
	return run(&b);
}
