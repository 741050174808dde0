/* cli_output.c: what convert and bake share: the output options (-o,
 * --to, --size, formats, exposure, threads, quiet, stats), their checks,
 * and the streamed write of a target: resampled one band ahead of the
 * writer, six files for `faces`. */
#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "envmap/cube.h"

static const char *const compressions[] = {
	[EM_EXR_NONE] = "none", [EM_EXR_RLE] = "rle", [EM_EXR_ZIPS] = "zips",
	[EM_EXR_ZIP] = "zip", [EM_EXR_PIZ] = "piz", [EM_EXR_PXR24] = "pxr24",
	[EM_EXR_B44] = "b44", [EM_EXR_B44A] = "b44a", [EM_EXR_DWAA] = "dwaa",
	[EM_EXR_DWAB] = "dwab",
};
#define NCOMP (sizeof compressions / sizeof compressions[0])

static const struct cli_opt output_path[] = {
	{ "output", 'o', "OUT", "output path (- for stdout, with --format)", CLI_OUT_PATH, NULL },
	CLI_OPT_END,
};

/* How any image file is written, maps or not (dfg's table too). */
static const struct cli_opt file_opts[] = {
	{ "float", 0, NULL, "EXR, KTX2, KTX, DDS: 32-bit float (default half)",
	  CLI_OUT_FLOAT, NULL },
	{ "compression", 0, "C", "EXR: none rle zips zip piz pxr24 b44 b44a dwaa dwab\n"
	  "(default zip)", CLI_OUT_COMPRESSION, NULL },
	{ "depth", 0, "8|16", "PNG bits per channel (default 8)", CLI_OUT_DEPTH, NULL },
	{ "png-level", 0, "0..9", "PNG zlib level (default 2: fast)", CLI_OUT_PNG_LEVEL, NULL },
	{ "format", 0, "F", "{formats} (default: from OUT's extension)", CLI_OUT_FORMAT, NULL },
	CLI_OPT_GROUP(cli_opt_threads),
	CLI_OPT_GROUP(cli_opt_quiet),
	{ "stats", 0, NULL, "print timings on stderr", CLI_OUT_STATS, NULL },
	CLI_OPT_END,
};

const struct cli_opt cli_output_file_opts[] = {
	CLI_OPT_GROUP(output_path),
	CLI_OPT_GROUP(file_opts),
	CLI_OPT_END,
};

/* An environment map's output: the file's options and the map's. */
const struct cli_opt cli_output_opts[] = {
	CLI_OPT_GROUP(output_path),
	{ "to", 't', "LAYOUT", "output layout: {layouts}", CLI_OUT_TO, NULL },
	{ "size", 's', "N", "output size: {sizes}", CLI_OUT_SIZE, NULL },
	{ "exposure", 0, "EV", "scale radiance by 2^EV", CLI_OUT_EXPOSURE, NULL },
	{ "tonemap", 0, "CURVE", "PNG: none (clip at 1, default), reinhard, aces",
	  CLI_OUT_TONEMAP, NULL },
	CLI_OPT_GROUP(cli_opt_face_names),
	CLI_OPT_GROUP(file_opts),
	CLI_OPT_END,
};

void cli_output_init(struct cli_output *o)
{
	memset(o, 0, sizeof *o);
	o->scale = 1.0f;
	em_write_opts_init(&o->wo);
	o->wo.writer = "envmap " EM_VERSION;
}

int cli_output_option(struct cli_output *o, const char *cmd, int id,
		      const char *arg)
{
	long v;
	double d;
	switch (id) {
	case CLI_OUT_PATH: o->path = arg; return EM_EXIT_OK;
	case CLI_OUT_TO: o->to_name = arg; return EM_EXIT_OK;
	case CLI_OUT_SIZE:
		if (cli_parse_long(arg, &o->size) != EM_OK || o->size < 1 ||
		    o->size > EM_LAYOUT_MAX_SIZE)
			return cli_usage_error(cmd, "'%s': size must be 1..%d", arg,
					       EM_LAYOUT_MAX_SIZE);
		return EM_EXIT_OK;
	case CLI_OUT_EXPOSURE:
		if (cli_parse_double(arg, &d) != EM_OK || fabs(d) > 64)
			return cli_usage_error(cmd, "'%s': exposure must be a number of "
					       "stops in -64..64", arg);
		o->scale = (float)exp2(d);
		return EM_EXIT_OK;
	case CLI_OUT_FLOAT: o->wo.exr_float = true; return EM_EXIT_OK;
	case CLI_OUT_COMPRESSION:
		for (size_t k = 1; k < NCOMP; k++)
			if (strcmp(arg, compressions[k]) == 0) {
				o->wo.exr_compression = (enum em_exr_compression)k;
				return EM_EXIT_OK;
			}
		return cli_usage_error(cmd, "'%s': unknown compression", arg);
	case CLI_OUT_DEPTH:
		if (cli_parse_long(arg, &v) != EM_OK || (v != 8 && v != 16))
			return cli_usage_error(cmd, "'%s': depth must be 8 or 16", arg);
		o->wo.png_depth = (int)v;
		return EM_EXIT_OK;
	case CLI_OUT_PNG_LEVEL:
		if (cli_parse_long(arg, &v) != EM_OK || v < 0 || v > 9)
			return cli_usage_error(cmd, "'%s': png level must be 0..9", arg);
		o->wo.png_level = (int)v;
		return EM_EXIT_OK;
	case CLI_OUT_TONEMAP: {
		static const char *const curves[] = {
			[EM_TONEMAP_NONE] = "none", [EM_TONEMAP_REINHARD] = "reinhard",
			[EM_TONEMAP_ACES] = "aces",
		};
		for (size_t k = 0; k < sizeof curves / sizeof *curves; k++)
			if (strcmp(arg, curves[k]) == 0) {
				o->wo.tonemap = (enum em_tonemap)k;
				return EM_EXIT_OK;
			}
		return cli_usage_error(cmd, "'%s': unknown tone curve (none, reinhard "
				       "or aces)", arg);
	}
	case CLI_OUT_FORMAT:
		if (!em_io_format_can_write(o->format = em_io_format_parse(arg))) {
			char names[64];
			em_io_format_list(names, sizeof names, EM_FORMAT_LIST_WRITABLE);
			return cli_usage_error(cmd, "'%s': unknown format (%s)", arg, names);
		}
		return EM_EXIT_OK;
	case CLI_ID_THREADS:
		if (cli_parse_threads(cmd, arg, &o->threads))
			return EM_EXIT_USAGE;
		o->wo.threads = o->threads;
		return EM_EXIT_OK;
	case CLI_ID_FACE_NAMES: return cli_parse_face_names(cmd, arg, &o->face_names);
	case CLI_ID_QUIET: o->quiet = true; return EM_EXIT_OK;
	case CLI_OUT_STATS: o->stats = true; return EM_EXIT_OK;
	}
	return EM_EXIT_USAGE;
}

const char *cli_path_dir(char *dir, size_t n, const char *path)
{
	const char *slash = strrchr(path, '/');
	if (!slash)
		snprintf(dir, n, ".");
	else
		snprintf(dir, n, "%.*s", slash == path ? 1 : (int)(slash - path), path);
	return dir;
}

/* "'file': why" through the diag printer (which tidies strerror's words). */
static int file_error(const char *file, int err)
{
	struct em_diag d;
	em_diag_init(&d);
	em_diag_fail(&d, EM_ERR_IO, file, 0, "%s", strerror(err));
	return cli_diag_error(&d, file, EM_ERR_IO);
}

/* One concrete file: not a directory, in a directory that exists. */
static int check_file(const char *file)
{
	struct stat st;
	char dir[4096];
	if (stat(file, &st) == 0 && S_ISDIR(st.st_mode))
		return file_error(file, EISDIR);
	if (stat(cli_path_dir(dir, sizeof dir, file), &st) != 0)
		return file_error(file, errno);
	if (!S_ISDIR(st.st_mode))
		return file_error(file, ENOTDIR);
	return EM_EXIT_OK;
}

int cli_output_check_file(struct cli_output *o, const char *cmd)
{
	if (!o->path)
		return cli_usage_error(cmd, "%s: -o OUT is required", cmd);
	if (strcmp(o->path, "-") == 0) {
		if (o->format == EM_FORMAT_NONE)
			return cli_usage_error(cmd, "'-': writing to stdout needs --format");
		if (isatty(STDOUT_FILENO))
			return cli_usage_error(cmd, "'-': refusing to write an image "
					       "to a terminal");
	} else {
		/* directories first: "unknown output format" would not say
		 * what is wrong with `-o out/` */
		size_t len = strlen(o->path);
		if (len && o->path[len - 1] == '/') {
			struct stat st;
			if (stat(o->path, &st) == 0 && S_ISDIR(st.st_mode))
				return file_error(o->path, EISDIR);
			em_error("'%s': names a directory, not a file", o->path);
			return EM_EXIT_FAIL;
		}
		/* the target and its directory, once, before any input is
		 * read (a %n path: per output, by the command) */
		if (!strstr(o->path, "%n") && cli_output_check_target(o, o->path))
			return EM_EXIT_FAIL;
		enum em_format named = em_io_format_from_path(o->path);
		if (o->format == EM_FORMAT_NONE &&
		    !em_io_format_can_write(o->format = named)) {
			char exts[64];
			em_io_format_list(exts, sizeof exts, EM_FORMAT_LIST_WRITABLE |
					  EM_FORMAT_LIST_EXT | EM_FORMAT_LIST_OR);
			return cli_usage_error(cmd, "'%s': unknown output format (use %s, "
					       "or --format)", o->path, exts);
		}
		/* a PNG named .exr misleads every later reader of the name */
		if (named != EM_FORMAT_NONE && named != o->format)
			return cli_usage_error(cmd, "'%s': --format %s, but the name says %s",
					       o->path, em_io_format_name(o->format),
					       em_io_format_name(named));
	}
	return EM_EXIT_OK;
}

int cli_output_check(struct cli_output *o, const char *cmd, int ninputs)
{
	if (!o->path)
		return cli_usage_error(cmd, "%s: -o OUT is required", cmd);
	/* a cube container keeps its own face order: any cube layout, or
	 * none, is written as the vstrip its writer takes (level 0 only) */
	enum em_format box = o->format ? o->format : em_io_format_from_path(o->path);
	if (em_io_format_can(box, EM_FORMAT_CAP_CUBE_CHAIN)) {
		if (o->to_name && cli_parse_layout(cmd, o->to_name, &o->to))
			return EM_EXIT_USAGE;
		if (o->to_name && !em_layout_is_cube(o->to))
			return cli_usage_error(cmd, "'%s': a %s file holds a cube map, not "
					       "the %s layout", o->path,
					       em_io_format_name(box), o->to_name);
		o->to_name = "vstrip";
	}
	if (!o->to_name)
		return cli_usage_error(cmd, "%s: --to LAYOUT is required", cmd);
	if (cli_parse_layout(cmd, o->to_name, &o->to))
		return EM_EXIT_USAGE;
	if (ninputs > 1 && !strstr(o->path, "%n"))
		return cli_usage_error(cmd, "'%s': with several inputs the output "
				       "needs %%n (the input's base name)", o->path);
	if (o->to == EM_LAYOUT_FACES && !strstr(o->path, "%s"))
		return cli_usage_error(cmd, "'%s': the faces layout needs %%s in "
				       "the output path (sky_%%s.exr)", o->path);
	if (o->to != EM_LAYOUT_FACES && strstr(o->path, "%s"))
		return cli_usage_error(cmd, "'%s': %%s names the six files of "
				       "--to faces", o->path);
	if (strcmp(o->path, "-") == 0 && (o->to == EM_LAYOUT_FACES || ninputs > 1))
		return cli_usage_error(cmd, "'-': stdout takes one image");
	int rc = cli_output_check_file(o, cmd);
	if (rc)
		return rc;
	/* what envmap records of the layout it writes */
	o->wo.alpha = em_layout_has_empty_texels(o->to);
	o->wo.layout = em_layout_name(o->to);
	o->wo.exr_envmap = em_layout_exr_envmap(o->to);
	return EM_EXIT_OK;
}

int cli_output_check_target(const struct cli_output *o, const char *path)
{
	if (strcmp(path, "-") == 0)
		return EM_EXIT_OK;
	for (int f = 0; f < (o->to == EM_LAYOUT_FACES ? 6 : 1); f++) {
		char file[4096];
		if (o->to == EM_LAYOUT_FACES)
			cli_path_subst(file, sizeof file, path, 's',
				       em_face_token(o->face_names, f));
		else
			snprintf(file, sizeof file, "%s", path);
		if (check_file(file))
			return EM_EXIT_FAIL;
	}
	return EM_EXIT_OK;
}

/* Writes one file; staged (kept as its complete temporary file for
 * em_io_commit) when it is one of the faces. */
static int save(const struct cli_output *o, const char *path,
		const struct em_rows *rows, bool stage)
{
	struct em_diag d;
	long clamped = 0;
	em_diag_init(&d);
	enum em_err e = stage ? em_io_stage_rows(path, o->format, rows, &o->wo,
						 &clamped, &d)
			      : em_io_save_rows(path, o->format, rows, &o->wo,
						&clamped, &d);
	if (e != EM_OK) {
		cli_diag_error(&d, path, e);
		if (strcmp(path, "-") == 0)
			cli_stdout_reported();
		return EM_EXIT_FAIL;
	}
	/* PNG's clipped texels: a few are highlights, more than CLIP_WARN
	 * percent is a map too bright for its exposure */
	enum { CLIP_WARN = 1 };
	static bool tonemap_told; /* once a run: every file has one format */
	bool linear = em_io_format_can(o->format, EM_FORMAT_CAP_FLOAT);
	double share = 100.0 * (double)clamped / ((double)rows->width * rows->height);
	if (o->quiet)
		return EM_EXIT_OK;
	if (clamped && linear)
		em_warn("'%s': %ld values beyond the half range clamped to 65504 "
			"(use --float)", path, clamped);
	else if (share > CLIP_WARN)
		em_warn("'%s': %.1f%% of texels clipped at 1.0 (try --exposure or "
			"--tonemap)", path, share);
	if (linear && o->wo.tonemap != EM_TONEMAP_NONE && !tonemap_told) {
		tonemap_told = true;
		em_warn("'%s': --tonemap ignored: %s stores linear radiance", path,
			em_io_format_name(o->format));
	}
	return EM_EXIT_OK;
}

/* Rows y0 + ... of a producer of the whole target: one face's file. */
struct part_rows {
	const struct em_rows *whole;
	int y0;
};

static const float *part_get(void *ctx, int y0, int n, float *scratch, enum em_err *err)
{
	const struct part_rows *p = ctx;
	return p->whole->get(p->whole->ctx, p->y0 + y0, n, scratch, err);
}

/* The files of target g (six for faces), their rows from src resampled
 * (whole NULL) or from whole, the rows of the whole target. */
static int write_target(const struct cli_output *o, const char *path,
			const struct em_source *src, const struct em_layout_geom *g,
			const struct em_resample_opts *ro, const struct em_rows *whole,
			double *resample_s)
{
	int rc = EM_EXIT_OK, files = g->layout == EM_LAYOUT_FACES ? 6 : 1;
	*resample_s = 0.0;
	for (int f = 0; f < files && rc == EM_EXIT_OK; f++) {
		char file[4096];
		struct em_resample_stream *st = NULL;
		int h = files == 6 ? g->size : g->height;
		struct em_rows rows;
		struct part_rows part = { whole, f * h };
		if (whole) {
			rows = (struct em_rows){ g->width, h, part_get, &part };
		} else if (em_resample_stream_open(&st, src, g, ro, f * h, h) != EM_OK) {
			em_error("'%s': %s", path, em_err_str(EM_ERR_NOMEM));
			rc = EM_EXIT_FAIL;
			break;
		} else {
			rows = (struct em_rows){ g->width, h, em_resample_stream_get, st };
		}
		if (files == 6)
			cli_path_subst(file, sizeof file, path, 's',
				       em_face_token(o->face_names, f));
		else
			snprintf(file, sizeof file, "%s", path);
		rc = save(o, file, &rows, files == 6);
		if (st)
			*resample_s += em_resample_stream_seconds(st);
		em_resample_stream_close(st);
	}
	/* The six faces replace their targets together, once all are
	 * written: never some new and some old. */
	if (files == 6 && rc != EM_EXIT_OK)
		em_io_discard();
	if (files == 6 && rc == EM_EXIT_OK) {
		struct em_diag d;
		const char *failed = NULL;
		em_diag_init(&d);
		enum em_err e = em_io_commit(&failed, &d);
		if (e != EM_OK)
			rc = cli_diag_error(&d, path, e);
	}
	return rc;
}

int cli_output_write(const struct cli_output *o, const char *path,
		     const struct em_source *src, const struct em_layout_geom *g,
		     const struct em_resample_opts *ro, double *resample_s)
{
	return write_target(o, path, src, g, ro, NULL, resample_s);
}

int cli_output_write_rows(const struct cli_output *o, const char *path,
			  const struct em_layout_geom *g, const struct em_rows *whole)
{
	double unused;
	return write_target(o, path, NULL, g, NULL, whole, &unused);
}
