/* cli.h: shared pieces of the command-line front end: messages, option
 * parsing, checked number and vector parsing, fast output formatting.
 * Only src/cli/ prints. */
#ifndef ENVMAP_CLI_H
#define ENVMAP_CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "envmap/err.h"
#include "envmap/layout.h"

#define EM_VERSION "0.1.0"

/* Exit codes. */
enum { EM_EXIT_OK = 0, EM_EXIT_FAIL = 1, EM_EXIT_USAGE = 2 };

/* "envmap: <message>\n" on stderr; messages are lowercase, name their
 * subject in quotes and have no full stop. */
void em_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void em_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* A usage error of command cmd (NULL: the top level): the message plus a
 * hint line; returns EM_EXIT_USAGE for `return cli_usage_error(...)`. */
int cli_usage_error(const char *cmd, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* Prints d's warnings (none when quiet) as "envmap: warning: 'file':line:
 * text", then how many were dropped. */
struct em_diag;
void cli_diag_warnings(const struct em_diag *d, bool quiet);
/* Prints d's error as "envmap: 'file':line: text"; when d says nothing,
 * subject and em_err_str(e) instead (an empty file: subject). Returns
 * EM_EXIT_FAIL, for `return cli_diag_error(...)`. d may be NULL. */
int cli_diag_error(const struct em_diag *d, const char *subject, enum em_err e);

/* The text of the latest error printed (em_error, cli_usage_error's
 * message, cli_diag_error), without "envmap: "; "" before any: for a
 * record of it in JSON output. */
const char *cli_last_error(void);

/* Flushes stdout and reports a write error (full disk, closed pipe) once;
 * returns false on failure. */
bool cli_stdout_ok(void);
/* A command has reported a failed write to stdout itself: stay quiet. */
void cli_stdout_reported(void);

/* ---- options: tables with their help (cli_opt.h) ---- */

#include "cli_opt.h"

/* ---- checked parsing (no printing) ---- */

/* Whole-string decimal integer; EM_ERR_INVALID or EM_ERR_RANGE. */
enum em_err cli_parse_long(const char *s, long *out);

/* Whole-string finite number; EM_ERR_INVALID or EM_ERR_RANGE (inf, nan). */
enum em_err cli_parse_double(const char *s, double *out);

/* Parses up to max numbers separated by blanks and/or single commas, up
 * to the end of s or a '#' comment. Fills *count with how many were
 * found, or returns EM_ERR_INVALID (*bad = start of the offending word)
 * for anything that is not a number, or EM_ERR_RANGE for more than max. */
enum em_err cli_parse_numbers(const char *s, size_t len, double *out,
			      int max, int *count, const char **bad);

/* ---- line reader: fast, bounded lines from a stream ---- */

#define CLI_LINE_MAX 4096

struct cli_lines {
	FILE *f;
	char *buf;
	size_t cap, start, end;
	long lineno;
	bool eof, error;
	int err_no; /* errno of the read error */
};

bool cli_lines_init(struct cli_lines *r, FILE *f);
void cli_lines_release(struct cli_lines *r);
/* Next line without its '\n' (and '\r'): 1 with *line, *len set; 0 at
 * end; -1 for a line over CLI_LINE_MAX bytes (skipped whole). r->lineno is
 * the line's number; r->error tells a read error at the end (r->err_no
 * its errno). */
int cli_lines_next(struct cli_lines *r, const char **line, size_t *len);

/* ---- output ---- */

/* Appends v as "%.6f" would print it; returns the new end. buf needs 64
 * bytes for |v| < 1e6, else up to 330 bytes. */
char *cli_fmt_fixed6(char *buf, double v);
char *cli_fmt_int(char *buf, long v);

/* ---- maps (cli_map.c) ---- */

#include "envmap/cube.h"
#include "envmap/io.h"
#include "envmap/sample.h"

struct cli_map {
	const char *path;
	struct em_image_meta meta;
	int width, height;           /* of the file (one face for faces) */
	struct em_layout_geom geom;
	struct em_sampler *sampler;  /* owns the pixels */
	const char *layout_from;     /* how the layout was found */
	bool want_stats;             /* set before loading: fill stats */
	bool quiet;                  /* set before loading: no warnings */
	enum em_face_names face_names; /* set before loading: %s's names */
	struct em_image_stats stats; /* of the file's pixels */
};

/* Loads path (a %s path: six face files) in layout `from` (NULL: the
 * recorded layout, OpenEXR's envmap attribute, else the aspect ratio).
 * Prints its errors; returns an exit code. */
int cli_map_load(struct cli_map *m, const char *path, const char *from,
		 const struct em_read_opts *ro, bool mips);
void cli_map_release(struct cli_map *m);
/* --max-texels N into ro (the cap on an input's texels, checked before
 * allocating), or a usage error of cmd (printed). */
int cli_parse_max_texels(const char *cmd, const char *arg,
			 struct em_read_opts *ro);
/* --face-names SET (em_face_names_parse) or a usage error of cmd. */
int cli_parse_face_names(const char *cmd, const char *arg,
			 enum em_face_names *out);
/* -j N: 1..1024 threads, or 0 for all cores, set for OpenMP and into
 * *threads (0: all cores); or a usage error of cmd (printed). */
int cli_parse_threads(const char *cmd, const char *arg, int *threads);
/* --level K into ro, likewise. */
int cli_parse_level(const char *cmd, const char *arg, struct em_read_opts *ro);
/* --clamp V: a positive radiance into *out, or a usage error of cmd. */
int cli_parse_clamp(const char *cmd, const char *arg, float *out);
/* True when both paths name one existing file (device and inode). */
bool cli_same_file(const char *a, const char *b);
/* Layout name or a usage error of cmd (printed). */
int cli_parse_layout(const char *cmd, const char *name, enum em_layout *out);
/* pattern with %<key> replaced by value; false if it does not fit. */
bool cli_path_subst(char *out, size_t n, const char *pattern, char key,
		    const char *value);

/* ---- output options shared by convert and bake (cli_output.c) ---- */

#include "envmap/resample.h"

enum {
	CLI_OUT_PATH = 100, CLI_OUT_TO, CLI_OUT_SIZE, CLI_OUT_EXPOSURE,
	CLI_OUT_FLOAT, CLI_OUT_COMPRESSION, CLI_OUT_DEPTH, CLI_OUT_PNG_LEVEL,
	CLI_OUT_FORMAT, CLI_OUT_STATS,
	CLI_OUT_TONEMAP,
};

/* The output options' rows (ids CLI_OUT_*), for CLI_OPT_GROUP: those of
 * any image file (-o, formats, --threads, --quiet, --stats), and those of
 * an environment map, which include them (--to, --size, --exposure,
 * --tonemap, --face-names). */
extern const struct cli_opt cli_output_file_opts[];
extern const struct cli_opt cli_output_opts[];

struct cli_output {
	const char *path, *to_name;
	enum em_layout to;
	enum em_format format;
	long size;   /* 0: the command's default */
	float scale; /* 2^exposure */
	int threads; /* 0: all cores */
	enum em_face_names face_names; /* of --to faces' six files */
	bool quiet, stats;
	struct em_write_opts wo;
};

void cli_output_init(struct cli_output *o);
/* An option of cli_output_opts (with --threads and --quiet): EM_EXIT_OK or
 * a usage error (printed; EM_EXIT_USAGE also for an id not of them). */
int cli_output_option(struct cli_output *o, const char *cmd, int id,
		      const char *arg);
/* After parsing, for any image file: -o given, stdout not a terminal and
 * with --format, the target's directory there (cli_output_check_target,
 * unless OUT holds %n), the format from the extension or --format and
 * the two agreeing. */
int cli_output_check_file(struct cli_output *o, const char *cmd);
/* After parsing: the required options, formats (an explicit --format
 * must agree with a known extension), %s and %n rules, and, for a path
 * without %n, cli_output_check_target; fills what the writers record.
 * EM_EXIT_USAGE or EM_EXIT_FAIL (a directory), printed. */
int cli_output_check(struct cli_output *o, const char *cmd, int ninputs);
/* One output path (%n replaced; %s expanded here for faces): each file
 * is no directory and its directory exists; else printed as "'FILE':
 * no such file or directory" and EM_EXIT_FAIL. "-" passes. */
int cli_output_check_target(const struct cli_output *o, const char *path);
/* path's directory ("." for a bare name, "/" for /x) into dir (n bytes);
 * returns dir. */
const char *cli_path_dir(char *dir, size_t n, const char *path);
/* Writes target g from src, resampled one band ahead of the writer (a %s
 * path for faces); *resample_s gets the resampling time. */
int cli_output_write(const struct cli_output *o, const char *path,
		     const struct em_source *src, const struct em_layout_geom *g,
		     const struct em_resample_opts *ro, double *resample_s);
/* The same from rows of the whole target g (g->height of them; the
 * bake's, an image's), pulled in order. */
int cli_output_write_rows(const struct cli_output *o, const char *path,
			  const struct em_layout_geom *g, const struct em_rows *whole);

/* ---- commands: one file each ---- */

extern const struct cli_command cli_cmd_bake, cli_cmd_convert, cli_cmd_diff,
	cli_cmd_info, cli_cmd_lookup;
extern const struct cli_command cli_cmd_prefilter, cli_cmd_sh, cli_cmd_dfg;
extern const struct cli_command cli_cmd_merge;

#endif
