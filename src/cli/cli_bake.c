/* cli_bake.c: `envmap bake`: ray-trace an OBJ scene from a point into an
 * environment map of any layout, through the same target enumeration as
 * convert (one code path for texel directions), by the sample driver
 * (progressive.h): fixed, adaptive (--noise) or timed (--time) sample
 * counts, a shard of the sample range (--shard), progress on stderr. */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_progress.h"
#include "envmap/bake.h"
#include "envmap/clock.h"

enum { OPT_ORIGIN = 1, OPT_SPP, OPT_SEED, OPT_SHADE, OPT_BOUNCES, OPT_RR_DEPTH, OPT_BG,
       OPT_BG_FROM, OPT_PROGRESS, OPT_NOISE, OPT_TIME, OPT_ERROR_OUT, OPT_SHARD };

static int run_bake(int argc, char **argv);

static const struct cli_opt bake_opts[] = {
	CLI_OPT_GROUP(cli_output_opts),
	{ "origin", 0, "X,Y,Z", "probe point (default: centre of the scene's bounds)",
	  OPT_ORIGIN, NULL },
	{ "shade", 0, "S", "path (default: path-traced radiance), albedo\n"
	  "(Kd times map_Kd, plus Ke), normal, distance", OPT_SHADE, NULL },
	{ "spp", 0, "N", "samples per texel, 1..1048576 (default 16 for path,\n"
	  "4 otherwise); the most with --noise (default 4096)\n"
	  "or --time (default 1048576)", OPT_SPP, NULL },
	{ "noise", 0, "T", "adaptive: a texel stops once the relative standard\n"
	  "error of its mean luminance is at most T", OPT_NOISE, NULL },
	{ "time", 0, "SECONDS", "passes of 1, 2, 4 ... samples per texel until the\n"
	  "budget; writes what was reached", OPT_TIME, NULL },
	{ "error-out", 0, "FILE", "also write each texel's standard error (RGB)",
	  OPT_ERROR_OUT, NULL },
	{ "shard", 0, "K/N", "only the K-th of N sample ranges, as float EXR\n"
	  "(envmap merge joins them); not with --noise or --time", OPT_SHARD, NULL },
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
		 "map: every texel of the output layout shoots rays over its footprint\n"
		 "into the scene. --size defaults to face 256, or its\n"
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
	double noise, seconds;
	const char *error_out;
	long shard, shards; /* K of N; 0: no shard */
	enum em_format error_format;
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
	case OPT_NOISE:
		if (cli_parse_double(arg, &b->noise) != EM_OK || !(b->noise > 0))
			return cli_usage_error("bake", "'%s': noise must be a relative error "
					       "> 0", arg);
		return EM_EXIT_OK;
	case OPT_TIME:
		if (cli_parse_double(arg, &b->seconds) != EM_OK || !(b->seconds > 0) ||
		    b->seconds > 1e9)
			return cli_usage_error("bake", "'%s': time must be seconds > 0", arg);
		return EM_EXIT_OK;
	case OPT_ERROR_OUT: b->error_out = arg; return EM_EXIT_OK;
	case OPT_SHARD: {
		const char *slash = strchr(arg, '/');
		char k[32];
		if (slash && (size_t)(slash - arg) < sizeof k) {
			memcpy(k, arg, (size_t)(slash - arg));
			k[slash - arg] = '\0';
		}
		if (!slash || (size_t)(slash - arg) >= sizeof k ||
		    cli_parse_long(k, &b->shard) != EM_OK ||
		    cli_parse_long(slash + 1, &b->shards) != EM_OK || b->shards < 1 ||
		    b->shards > EM_BAKE_SPP_MAX || b->shard < 1 || b->shard > b->shards)
			return cli_usage_error("bake", "'%s': shard must be K/N with "
					       "1 <= K <= N", arg);
		return EM_EXIT_OK;
	}
	case CLI_ID_MAX_TEXELS:
		if (cli_parse_max_texels("bake", arg, &b->rd))
			return EM_EXIT_USAGE;
		b->bo.max_texels = b->rd.max_texels;
		return EM_EXIT_OK;
	}
	return cli_output_option(&b->out, "bake", a->id, arg);
}

static uint64_t bake_rays(const void *ctx)
{
	return em_bake_rays(ctx);
}

/* The driver's rows for the writers: traced band by band, one band
 * ahead of the writer (or, under --time, all at once first), the errors
 * kept whole for --error-out. */
struct trace {
	struct em_keyed_source src;
	const struct em_layout_geom *g;
	struct em_progressive_opts po;
	struct em_image whole, error; /* whole: the --time run's means */
	struct em_progressive_stats st;
	double seconds;
};

/* One band, on the read-ahead's thread (em_rows_stream_open). */
static enum em_err trace_rows(void *ctx, int y0, int n, float *buf)
{
	struct trace *t = ctx;
	return em_progressive_rows(&t->src, t->g, &t->po, y0, n, buf,
				   t->error.px ? em_image_at(&t->error, 0, y0) : NULL, &t->st);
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

/* The record of this bake (bake.h's em_bake_meta) into buf, and the
 * shard's sample range into po. */
static int describe(const struct bake *b, const struct em_bake *bk,
		    const struct em_layout_geom *g, struct em_progressive_opts *po,
		    char *buf, size_t n)
{
	struct em_bake_meta m;
	em_bake_meta_init(&m);
	uint32_t spp = po->spp;
	long k = b->shards ? b->shard : 1, nk = b->shards ? b->shards : 1;
	po->first = (uint32_t)((uint64_t)spp * (uint64_t)(k - 1) / (uint64_t)nk);
	po->spp = (uint32_t)((uint64_t)spp * (uint64_t)k / (uint64_t)nk) - po->first;
	enum em_err e = em_bake_meta_set(&m, "shard", "%ld/%ld", k, nk);
	if (e == EM_OK)
		e = em_bake_meta_set(&m, "samples", "%u+%u", po->first, po->spp);
	if (e == EM_OK)
		e = em_bake_meta_set(&m, "spp", "%u", spp);
	if (e == EM_OK)
		e = em_bake_meta_set(&m, "layout", "%s", em_layout_name(g->layout));
	if (e == EM_OK)
		e = em_bake_meta_set(&m, "size", "%d", g->size);
	if (e == EM_OK)
		e = em_bake_meta_set(&m, "exposure", "%.9g", (double)b->out.scale);
	if (e == EM_OK && b->noise > 0)
		e = em_bake_meta_set(&m, "noise", "%.9g", b->noise);
	if (e == EM_OK && b->seconds > 0)
		e = em_bake_meta_set(&m, "time", "%.9g", b->seconds);
	if (e == EM_OK)
		e = em_bake_meta_set(&m, "version", "%s", EM_VERSION);
	if (e == EM_OK)
		e = em_bake_describe(bk, &m);
	if (e != EM_OK || em_bake_meta_format(&m, buf, n) >= n) {
		em_error("'%s': the bake's record does not fit", b->out.path);
		return EM_EXIT_FAIL;
	}
	return EM_EXIT_OK;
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
	struct trace tr;
	memset(&tr, 0, sizeof tr);
	tr.g = &g;
	em_bake_source(bk, &tr.src);
	em_bake_progressive_opts(bk, &tr.po);
	char record[EM_META_BAKE];
	rc = describe(b, bk, &g, &tr.po, record, sizeof record);
	if (rc)
		goto out;
	b->out.wo.bake = record;
	tr.po.noise = b->noise;
	tr.po.seconds = b->seconds;
	tr.po.scale = b->out.scale;
	struct cli_progress pr;
	memset(&pr, 0, sizeof pr);
	pr.what = "bake";
	pr.rays = bake_rays;
	pr.ctx = bk;
	pr.seconds = b->seconds;
	pr.tty = isatty(STDERR_FILENO);
	tr.po.progress = &pr.count;
	bool show = !b->out.quiet && (b->progress || pr.tty);
	if (show) /* a pass over the target, only when shown */
		atomic_store(&pr.count.total, em_progressive_total(&g, &tr.po));
	bool started = show && cli_progress_start(&pr);
	double t1 = em_clock_now();
	enum em_err te = EM_OK;
	if (b->error_out)
		te = em_image_init(&tr.error, g.width, g.height, EM_IMAGE_MAX_TEXELS);
	if (te == EM_OK && b->seconds > 0) { /* one budget for the whole map */
		te = em_image_init(&tr.whole, g.width, g.height, EM_IMAGE_MAX_TEXELS);
		if (te == EM_OK)
			te = em_progressive_rows(&tr.src, &g, &tr.po, 0, g.height, tr.whole.px,
						 tr.error.px, &tr.st);
		tr.seconds = em_clock_now() - t1;
	}
	if (te != EM_OK) {
		em_error("'%s': %s", b->out.path, em_err_str(te));
		rc = EM_EXIT_FAIL;
	}
	struct em_rows rows;
	struct em_resample_stream *ahead = NULL;
	if (tr.whole.px)
		em_rows_from_image(&rows, &tr.whole);
	else if (rc == EM_EXIT_OK &&
		 em_rows_stream_open(&ahead, trace_rows, &tr, g.width, 0, g.height, 0) == EM_OK)
		rows = (struct em_rows){ g.width, g.height, em_resample_stream_get, ahead };
	else if (rc == EM_EXIT_OK)
		rc = cli_diag_error(NULL, b->out.path, EM_ERR_NOMEM);
	if (rc == EM_EXIT_OK)
		rc = cli_output_write_rows(&b->out, b->out.path, &g, &rows);
	if (ahead) {
		tr.seconds = em_resample_stream_seconds(ahead);
		em_resample_stream_close(ahead); /* waits for the worker */
	}
	if (started)
		cli_progress_end(&pr, tr.seconds);
	if (rc == EM_EXIT_OK && b->error_out) {
		struct cli_output eo = b->out;
		eo.path = b->error_out;
		eo.format = b->error_format;
		eo.wo.bake = NULL; /* not a shard: merge must refuse it */
		em_rows_from_image(&rows, &tr.error);
		rc = cli_output_write_rows(&eo, eo.path, &g, &rows);
	}
	double t2 = em_clock_now();
	if (rc == EM_EXIT_OK && b->out.stats)
		fprintf(stderr, "envmap: stats: '%s' -> '%s' %dx%d, spp %u..%u (mean %.1f%s), %s: "
			"load %.3f s (BVH %.3f s, %zu emissive triangles), trace %.3f s, %llu "
			"rays, %.2f Mrays/s, total with writing %.3f s\n", b->scene, b->out.path,
			g.width, g.height, tr.st.spp_min, tr.st.spp_max,
			tr.st.texels ? (double)tr.st.samples / (double)tr.st.texels : 0.0,
			tr.st.out_of_time ? ", out of time" : "", em_shade_name(b->bo.shade),
			t1 - t0, em_bake_build_seconds(bk), em_bake_emitters(bk), tr.seconds,
			(unsigned long long)em_bake_rays(bk),
			(double)em_bake_rays(bk) / tr.seconds / 1e6, t2 - t0);
	em_image_release(&tr.whole);
	em_image_release(&tr.error);
out:
	em_bake_free(bk);
	cli_map_release(&bgmap);
	em_mesh_release(&mesh);
	return rc;
}

/* --error-out FILE: a file of its own format (from its name), %s as -o. */
static int check_error_out(struct bake *b)
{
	struct cli_output eo = b->out;
	eo.path = b->error_out;
	eo.format = EM_FORMAT_NONE;
	if ((b->out.to == EM_LAYOUT_FACES) != (strstr(eo.path, "%s") != NULL))
		return cli_usage_error("bake", "'%s': --error-out needs %%s exactly when "
				       "--to faces", eo.path);
	if (strcmp(eo.path, "-") == 0 || strcmp(b->out.path, "-") == 0 ||
	    strcmp(eo.path, b->out.path) == 0)
		return cli_usage_error("bake", "'%s': --error-out needs a file of its own",
				       eo.path);
	int rc = cli_output_check_file(&eo, "bake");
	b->error_format = eo.format;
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
	/* a budget without --spp: as many as it takes (Cycles' 4096 for
	 * --noise), as fit (--time) */
	if (!b.bo.spp && (b.noise > 0 || b.seconds > 0))
		b.bo.spp = b.seconds > 0 ? EM_BAKE_SPP_MAX : 4096;
	if (b.shards && (b.noise > 0 || b.seconds > 0))
		return cli_usage_error("bake", "--shard takes a fixed --spp: --noise and "
				       "--time stop at other samples on each machine");
	if (b.shards && (b.out.format != EM_FORMAT_EXR || b.out.to == EM_LAYOUT_FACES))
		return cli_usage_error("bake", "'%s': a shard is one OpenEXR file", b.out.path);
	if (b.shards > em_bake_opts_spp(&b.bo))
		return cli_usage_error("bake", "'%ld/%ld': more shards than samples per "
				       "texel", b.shard, b.shards);
	if (b.shards)
		b.out.wo.exr_float = true; /* a merge must not add half's rounding */
	if (b.error_out && (rc = check_error_out(&b)))
		return rc;
	return run(&b);
}
