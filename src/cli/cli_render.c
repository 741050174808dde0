/* cli_render.c: `envmap render`: a map on a ball (or a mesh) through a
 * camera, its Monte Carlo reference, the ray-traced truth inside a scene,
 * and contact sheets of several maps. Parses, loads and saves; the
 * picture is render.h's. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "envmap/bake.h"
#include "envmap/clock.h"
#include "envmap/render.h"
#include "envmap/resample.h"
#include "envmap/sheet.h"

enum {
	OPT_SIZE = 1, OPT_OBJECT, OPT_MATERIAL, OPT_ALBEDO, OPT_CAMERA, OPT_VIEW,
	OPT_BACKGROUND, OPT_SHEET, OPT_TRUTH, OPT_ORIGIN, OPT_RADIUS, OPT_SPP,
	OPT_REFERENCE, OPT_PROXY,
};

static int run(int argc, char **argv);

static const struct cli_opt render_opts[] = {
	CLI_OPT_GROUP(cli_output_file_opts),
	{ "size", 's', "WxH", "image size in pixels (default 512x512)", OPT_SIZE, NULL },
	{ "object", 0, "sphere|FILE.obj", "the unit ball (default), or a mesh moved and\n"
	  "scaled into it", OPT_OBJECT, NULL },
	{ "material", 'm', "M", "mirror (default), lambert or ggx:R (roughness 0..1)",
	  OPT_MATERIAL, NULL },
	{ "albedo", 0, "R,G,B", "mirror reflectance, lambert albedo, ggx F0\n"
	  "(default 1,1,1)", OPT_ALBEDO, NULL },
	{ "camera", 0, "ortho|persp:FOV", "orthographic, framing the ball (default), or\n"
	  "a pinhole with a vertical field of view of FOV degrees", OPT_CAMERA, NULL },
	{ "view", 0, "YAW,PITCH[,DIST]", "view direction in degrees (default 0,0: along\n"
	  "-Z; yaw 90 looks at +X) and the pinhole's distance", OPT_VIEW, NULL },
	{ "background", 0, "map|none|R,G,B", "behind the object: the map (default), none\n"
	  "(alpha 0) or a colour", OPT_BACKGROUND, NULL },
	CLI_OPT_GROUP(cli_output_tone_opts),
	{ "sheet", 0, NULL, "a labelled PNG of each MAP: mirror, ggx 0.25,\n"
	  "ggx 0.5 and lambert balls and the map as a cross", OPT_SHEET, NULL },
	{ "reference", 0, NULL, "Monte Carlo over the map as a distant light\n"
	  "(--spp samples a pixel): the split sum's reference", OPT_REFERENCE, NULL },
	{ "truth", 0, "SCENE.obj", "the object inside SCENE at --origin, ray-traced\n"
	  "(MAP, if given, lights escaping rays)", OPT_TRUTH, NULL },
	{ "origin", 0, "X,Y,Z", "the object's centre in scene units, the map's\n"
	  "probe point (default 0,0,0)", OPT_ORIGIN, NULL },
	{ "radius", 0, "R", "the object's radius in scene units (default 1)", OPT_RADIUS, NULL },
	{ "spp", 0, "N", "--reference and --truth: samples a pixel (default 64)", OPT_SPP, NULL },
	{ "proxy", 0, "box:X0,Y0,Z0,X1,Y1,Z1", "parallax-corrected lookups against this\n"
	  "box (scene units) around the probe point", OPT_PROXY, NULL },
	CLI_OPT_GROUP(cli_opt_from),
	CLI_OPT_GROUP(cli_opt_max_texels),
	CLI_OPT_GROUP(cli_opt_help),
	CLI_OPT_END,
};

const struct cli_command cli_cmd_render = {
	.name = "render",
	.summary = "render a map on a mirror, glossy or diffuse ball",
	.usage = "MAP -o OUT [--material M] [--camera C] [--view Y,P[,D]] [options]\n"
		 "MAP... -o OUT.png --sheet [options]\n"
		 "[MAP] -o OUT --truth SCENE.obj --origin X,Y,Z [--radius R] [options]",
	.about = "Render an environment map ({formats}; any\n"
		 "layout: --from, else as convert finds it) on the unit ball or a mesh,\n"
		 "seen through a camera: mirror, GGX (the prefiltered map times the\n"
		 "split-sum DFG) or Lambert (the irradiance E/pi). The default camera looks\n"
		 "along -Z from +Z, so ortho with a mirror is the sphere map. --reference\n"
		 "shades by Monte Carlo over the map, --truth ray-traces SCENE around the\n"
		 "object, for envmap diff against either.",
	.opts = render_opts,
	.run = run,
};

#define MAX_MAPS 64

struct render {
	struct cli_output out;
	struct em_render_opts ro;
	struct em_camera cam;
	struct em_read_opts rd;
	const char *maps[MAX_MAPS], *from, *object, *truth;
	int nmaps;
	long w, h;
	bool sheet, size_set, origin_set, radius_set, spp_set;
};

/* n_min .. n_max finite numbers, comma-separated, into v; false otherwise. */
static bool numbers(const char *arg, double *v, int n_min, int n_max, int *n)
{
	const char *bad;
	if (cli_parse_numbers(arg, strlen(arg), v, n_max, n, &bad) != EM_OK ||
	    *n < n_min)
		return false;
	for (int k = 0; k < *n; k++)
		if (!isfinite(v[k]))
			return false;
	return true;
}

static int parse_size(struct render *r, const char *arg)
{
	char *x = strchr(arg, 'x'), w[32];
	if (x && (size_t)(x - arg) < sizeof w) {
		snprintf(w, sizeof w, "%.*s", (int)(x - arg), arg);
		if (cli_parse_long(w, &r->w) == EM_OK && cli_parse_long(x + 1, &r->h) == EM_OK &&
		    em_image_check_size(r->w, r->h, 0) == EM_OK) {
			r->size_set = true;
			return EM_EXIT_OK;
		}
	}
	return cli_usage_error("render", "'%s': size must be WxH, each 1..%d", arg,
			       EM_IMAGE_MAX_DIM);
}

static int parse_option(struct render *r, const struct cli_arg *a)
{
	const char *arg = a->value;
	double v[6];
	int n;
	long l;
	enum em_err e;
	switch (a->id) {
	case OPT_MATERIAL: {
		double c[3] = { r->ro.mat.color[0], r->ro.mat.color[1], r->ro.mat.color[2] };
		if ((e = em_mat_parse(arg, &r->ro.mat)) != EM_OK)
			return cli_usage_error("render", e == EM_ERR_RANGE ? "'%s': roughness "
					       "must be 0..1" : "'%s': unknown material (mirror, "
					       "lambert, ggx:R)", arg);
		memcpy(r->ro.mat.color, c, sizeof c); /* --albedo, given before */
		return EM_EXIT_OK;
	}
	case OPT_ALBEDO:
		if (!numbers(arg, v, 3, 3, &n) || v[0] < 0 || v[1] < 0 || v[2] < 0)
			return cli_usage_error("render", "'%s': --albedo takes R,G,B >= 0", arg);
		memcpy(r->ro.mat.color, v, sizeof r->ro.mat.color);
		return EM_EXIT_OK;
	case OPT_CAMERA:
		if ((e = em_camera_parse(arg, &r->cam)) != EM_OK)
			return cli_usage_error("render", e == EM_ERR_RANGE ? "'%s': the field of "
					       "view must be in (0, 180) degrees" : "'%s': unknown "
					       "camera (ortho, persp:FOV)", arg);
		return EM_EXIT_OK;
	case OPT_VIEW:
		if (!numbers(arg, v, 2, 3, &n) || fabs(v[1]) > 90 || (n == 3 && !(v[2] > 1)))
			return cli_usage_error("render", "'%s': --view takes YAW,PITCH[,DIST], "
					       "pitch in -90..90, DIST > 1", arg);
		r->cam.yaw = v[0];
		r->cam.pitch = v[1];
		r->cam.dist = n == 3 ? v[2] : 0.0;
		return EM_EXIT_OK;
	case OPT_BACKGROUND:
		if (strcmp(arg, "map") == 0 || strcmp(arg, "none") == 0) {
			r->ro.bg = arg[0] == 'm' ? EM_BG_MAP : EM_BG_NONE;
			return EM_EXIT_OK;
		}
		if (!numbers(arg, v, 3, 3, &n))
			return cli_usage_error("render", "'%s': --background takes map, none "
					       "or R,G,B", arg);
		r->ro.bg = EM_BG_COLOR;
		for (int k = 0; k < 3; k++)
			r->ro.bg_rgb[k] = (float)v[k];
		return EM_EXIT_OK;
	case OPT_ORIGIN:
		if (!numbers(arg, v, 3, 3, &n))
			return cli_usage_error("render", "'%s': --origin takes X,Y,Z", arg);
		r->ro.origin = em_vec3(v[0], v[1], v[2]);
		r->origin_set = true;
		return EM_EXIT_OK;
	case OPT_RADIUS:
		if (cli_parse_double(arg, &v[0]) != EM_OK || !(v[0] > 0))
			return cli_usage_error("render", "'%s': radius must be > 0", arg);
		r->ro.radius = v[0];
		r->radius_set = true;
		return EM_EXIT_OK;
	case OPT_SPP:
		if (cli_parse_long(arg, &l) != EM_OK || l < 1 || l > 1 << 20)
			return cli_usage_error("render", "'%s': spp must be 1..%d", arg, 1 << 20);
		r->ro.spp = (int)l;
		r->spp_set = true;
		return EM_EXIT_OK;
	case OPT_PROXY:
		if (strncmp(arg, "box:", 4) != 0 || !numbers(arg + 4, v, 6, 6, &n) ||
		    !(v[0] < v[3] && v[1] < v[4] && v[2] < v[5]))
			return cli_usage_error("render", "'%s': --proxy takes box:XMIN,YMIN,"
					       "ZMIN,XMAX,YMAX,ZMAX (min < max)", arg);
		r->ro.proxy = true;
		memcpy(r->ro.box_min, v, sizeof r->ro.box_min);
		memcpy(r->ro.box_max, v + 3, sizeof r->ro.box_max);
		return EM_EXIT_OK;
	}
	return cli_output_option(&r->out, "render", a->id, arg);
}

static int on_option(void *ctx, const struct cli_arg *a)
{
	struct render *r = ctx;
	switch (a->id) {
	case CLI_POSITIONAL:
		if (r->nmaps == MAX_MAPS)
			return cli_usage_error("render", "render: at most %d maps", MAX_MAPS);
		r->maps[r->nmaps++] = a->value;
		return EM_EXIT_OK;
	case OPT_SIZE: return parse_size(r, a->value);
	case OPT_OBJECT: r->object = a->value; return EM_EXIT_OK;
	case OPT_SHEET: r->sheet = true; return EM_EXIT_OK;
	case OPT_REFERENCE: r->ro.light = EM_LIGHT_REFERENCE; return EM_EXIT_OK;
	case OPT_TRUTH: r->truth = a->value; return EM_EXIT_OK;
	case CLI_ID_FROM: r->from = a->value; return EM_EXIT_OK;
	case CLI_ID_MAX_TEXELS: return cli_parse_max_texels("render", a->value, &r->rd);
	}
	return parse_option(r, a);
}

/* An option given where nothing reads it: said, since a user who gives
 * --spp 4096 to the split sum expects it to do something. */
static void unused(bool given, bool used, const char *opt, const char *users)
{
	if (given && !used)
		em_warn("render: %s has no effect without %s", opt, users);
}

/* The combinations the options allow. */
static int check(struct render *r)
{
	const char *c = "render";
	if (r->truth && r->ro.light == EM_LIGHT_REFERENCE)
		return cli_usage_error(c, "render: --truth and --reference are two references: "
				       "pick one");
	if (r->sheet && (r->truth || r->ro.light == EM_LIGHT_REFERENCE || r->object))
		return cli_usage_error(c, "render: --sheet shows the maps on balls: no --truth, "
				       "--reference or --object");
	if (r->nmaps == 0 && !r->truth)
		return cli_usage_error(c, "render: no map given");
	if (r->nmaps > 1 && !r->sheet)
		return cli_usage_error(c, "render: several maps need --sheet");
	int rc = cli_output_check_file(&r->out, c);
	if (rc)
		return rc;
	if (r->sheet && r->out.format != EM_FORMAT_PNG)
		return cli_usage_error(c, "'%s': a sheet is a PNG", r->out.path);
	if (em_view_init(&r->ro.view, &r->cam, (int)r->w, (int)r->h) != EM_OK)
		return cli_usage_error(c, "render: the view does not fit the camera");
	r->out.wo.alpha = r->ro.bg == EM_BG_NONE;
	if (!r->out.quiet) {
		bool placed = r->truth || r->ro.proxy; /* scene units matter */
		unused(r->origin_set, placed, "--origin", "--truth or --proxy");
		unused(r->radius_set, placed, "--radius", "--truth or --proxy");
		unused(r->spp_set, r->truth || r->ro.light == EM_LIGHT_REFERENCE, "--spp",
		       "--truth or --reference");
	}
	return EM_EXIT_OK;
}

/* An OBJ (the object, the truth's scene): loaded, or the error printed. */
static int load_mesh(const struct render *r, const char *path, struct em_mesh *m)
{
	struct em_diag d;
	em_diag_init(&d);
	enum em_err e = em_obj_load(path, NULL, m, &d);
	cli_diag_warnings(&d, r->out.quiet);
	if (e != EM_OK) {
		em_mesh_release(m);
		return cli_diag_error(&d, path, e);
	}
	return EM_EXIT_OK;
}

/* Rows of balls and crosses, one per map, into one PNG. */
static int run_sheet(struct render *r)
{
	int rows = r->nmaps, cols = EM_PREVIEW_TILES, rc = EM_EXIT_OK;
	struct em_image *img = calloc((size_t)rows * cols, sizeof *img);
	struct em_sheet_tile *tiles = calloc((size_t)rows * cols, sizeof *tiles);
	const char **names = calloc((size_t)rows, sizeof *names);
	if (!img || !tiles || !names) {
		em_error("%s", em_err_str(EM_ERR_NOMEM));
		rc = EM_EXIT_FAIL;
	}
	/* a map per thread, each single-threaded inside (OpenMP does not
	 * nest): a map's many small steps would each wait for the others'
	 * threads */
	#pragma omp parallel for schedule(dynamic, 1) if (rc == EM_EXIT_OK)
	for (int i = 0; i < rows; i++) {
		int f;
		#pragma omp atomic read
		f = rc;
		if (f)
			continue;
		struct cli_map m = { .quiet = r->out.quiet };
		enum em_err e = EM_OK;
		if ((f = cli_map_load(&m, r->maps[i], r->from, &r->rd, true)) == EM_EXIT_OK &&
		    (e = em_render_preview(m.sampler, &r->ro, r->out.wo.tonemap,
					   img + (size_t)i * cols)) != EM_OK) {
			em_error("'%s': %s", r->maps[i], em_err_str(e));
			f = EM_EXIT_FAIL;
		}
		cli_map_release(&m);
		if (f) {
			#pragma omp atomic write
			rc = f;
		}
	}
	for (int i = 0; i < rows && rc == EM_EXIT_OK; i++) {
		const char *slash = strrchr(r->maps[i], '/');
		names[i] = slash ? slash + 1 : r->maps[i];
		for (int k = 0; k < cols; k++)
			tiles[i * cols + k] = (struct em_sheet_tile){ &img[i * cols + k],
								   em_preview_labels[k] };
	}
	if (rc == EM_EXIT_OK) {
		struct em_sheet_opts so;
		struct em_image sheet = { 0, 0, NULL };
		em_sheet_opts_init(&so);
		enum em_err e = em_sheet_compose(tiles, rows, cols, names, &so, &sheet);
		if (e != EM_OK) {
			em_error("'%s': %s", r->out.path, em_err_str(e));
			rc = EM_EXIT_FAIL;
		} else {
			r->out.wo.tonemap = EM_TONEMAP_NONE; /* the tiles are display values */
			rc = cli_output_save_image(&r->out, &sheet);
		}
		em_image_release(&sheet);
	}
	for (int i = 0; img && i < rows * cols; i++)
		em_image_release(&img[i]);
	free(img);
	free(tiles);
	free(names);
	return rc;
}

/* The picture's bands, rendered on the read-ahead's thread while the
 * writer encodes the band before, by a team one thread smaller than
 * --threads: the writer has a core of its own. A full team shares the
 * cores with it, and its threads spin at every band's barrier while the
 * writer has a member preempted (1024x1024 ggx:0.5 on 2 cores: up to
 * 1.1 s of CPU for 0.2 s of work). */
static enum em_err render_rows(void *ctx, int y0, int n, float *buf)
{
	return em_render_rows(ctx, y0, n, buf);
}

static int run_one(struct render *r)
{
	struct cli_map m = { .quiet = r->out.quiet };
	struct em_mesh obj, scene;
	struct em_bake *bake = NULL;
	struct em_render *ren = NULL;
	bool have_obj = false, have_scene = false;
	double t0 = em_clock_now();
	memset(&obj, 0, sizeof obj);
	memset(&scene, 0, sizeof scene);
	int rc = r->nmaps ? cli_map_load(&m, r->maps[0], r->from, &r->rd, true) : EM_EXIT_OK;
	if (rc == EM_EXIT_OK && r->object && strcmp(r->object, "sphere") != 0)
		have_obj = (rc = load_mesh(r, r->object, &obj)) == EM_EXIT_OK;
	if (rc == EM_EXIT_OK && r->truth)
		have_scene = (rc = load_mesh(r, r->truth, &scene)) == EM_EXIT_OK;
	if (have_scene) {
		struct em_bake_opts bo;
		struct em_diag d;
		em_bake_opts_init(&bo);
		bo.origin = r->ro.origin;
		bo.origin_set = true;
		bo.bg_map = m.sampler;
		bo.max_texels = r->rd.max_texels;
		em_diag_init(&d);
		enum em_err e = em_bake_create(&bake, &scene, &bo, &d);
		cli_diag_warnings(&d, r->out.quiet);
		if (e != EM_OK)
			rc = cli_diag_error(&d, r->truth, e);
		r->ro.light = EM_LIGHT_SCENE;
	}
	double t1 = em_clock_now(), render_s = 0.0;
	int w = r->ro.view.width, h = r->ro.view.height;
	struct em_resample_stream *ahead = NULL;
	int team = omp_get_max_threads() > 1 ? omp_get_max_threads() - 1 : 1;
	if (rc == EM_EXIT_OK) {
		enum em_err e = em_render_create(&ren, &r->ro, m.sampler, have_obj ? &obj : NULL,
						 bake);
		if (e == EM_OK)
			e = em_rows_stream_open(&ahead, render_rows, ren, w, 0, h, team);
		if (e != EM_OK) {
			em_error("'%s': %s", have_obj ? r->object : r->nmaps ? r->maps[0] : r->truth,
				 em_err_str(e));
			rc = EM_EXIT_FAIL;
		}
	}
	if (rc == EM_EXIT_OK) {
		/* the picture is not a map: the writer reads only its size
		 * (exr_envmap -1 records no layout) */
		struct em_layout_geom g = { .layout = EM_LAYOUT_SPHERE, .width = w, .height = h };
		struct em_rows rows = { w, h, em_resample_stream_get, ahead };
		rc = cli_output_write_rows(&r->out, r->out.path, &g, &rows);
		render_s = em_resample_stream_seconds(ahead);
	}
	em_resample_stream_close(ahead);
	if (rc == EM_EXIT_OK && r->out.stats)
		fprintf(stderr, "envmap: stats: '%s' %dx%d: load %.3f s, render %.3f s (one band "
			"ahead of the writer), total with writing %.3f s\n", r->out.path, w, h,
			t1 - t0, render_s, em_clock_now() - t1);
	em_render_free(ren);
	em_bake_free(bake);
	if (have_scene)
		em_mesh_release(&scene);
	if (have_obj)
		em_mesh_release(&obj);
	cli_map_release(&m);
	return rc;
}

static int run(int argc, char **argv)
{
	struct render r;
	memset(&r, 0, sizeof r);
	cli_output_init(&r.out);
	em_render_opts_init(&r.ro);
	em_camera_init(&r.cam);
	em_read_opts_init(&r.rd);
	r.w = r.h = 512;
	enum cli_parsed st = cli_parse(&cli_cmd_render, argc, argv, on_option, &r);
	if (st != CLI_RUN)
		return cli_parsed_exit(st);
	if (r.sheet && !r.size_set) /* a tile of a page of them */
		r.w = r.h = 256;
	int rc = check(&r);
	if (rc)
		return rc;
	r.ro.scale = r.out.scale;
	r.rd.threads = r.out.threads;
	return r.sheet ? run_sheet(&r) : run_one(&r);
}
