/* cli_merge.c: `envmap merge`: the shards of a bake (bake --shard K/N)
 * into the map one run with all their samples gives: each texel the
 * mean of the shards' means weighed by the samples each drew there (the
 * driver's own count, em_progressive_combine). Every shard is checked
 * before anything is written: its record (bake.h's em_bake_meta) must
 * agree with the first's on everything but the range, and the ranges
 * must cover 0 .. spp - 1 once each. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_json.h"
#include "envmap/bake.h"
#include "envmap/clock.h"

static int run_merge(int argc, char **argv);

static const struct cli_opt merge_opts[] = {
	CLI_OPT_GROUP(cli_output_file_opts),
	CLI_OPT_GROUP(cli_opt_json),
	CLI_OPT_GROUP(cli_opt_help),
	CLI_OPT_END,
};

const struct cli_command cli_cmd_merge = {
	.name = "merge",
	.summary = "combine the shards of a bake (bake --shard K/N) into one map",
	.usage = "SHARD.exr... -o OUT [options]",
	.about = "Combine the files of `envmap bake --shard K/N` into the map one bake\n"
		 "with all their samples gives. The shards must come from the same\n"
		 "scene, layout, size, origin, seed, spp, shading, bounces, background,\n"
		 "exposure and version, and their sample ranges must cover every sample\n"
		 "once; otherwise nothing is written.",
	.opts = merge_opts,
	.run = run_merge,
};

struct shard {
	const char *path;
	struct em_image img;
	struct em_bake_meta rec;
	uint32_t first, count;
};

struct merge {
	struct cli_output out;
	bool json;
	int n;
	struct shard *s;
};

static int on_option(void *ctx, const struct cli_arg *a)
{
	struct merge *m = ctx;
	if (a->id == CLI_POSITIONAL) {
		m->s[m->n++].path = a->value;
		return EM_EXIT_OK;
	}
	if (a->id == CLI_ID_JSON) {
		m->json = true;
		return EM_EXIT_OK;
	}
	return cli_output_option(&m->out, "merge", a->id, a->value);
}

/* Whole-string unsigned decimal into *v, at most max. */
static bool parse_u(const char *s, uint64_t max, uint64_t *v)
{
	long x;
	if (!s || cli_parse_long(s, &x) != EM_OK || x < 0 || (uint64_t)x > max)
		return false;
	*v = (uint64_t)x;
	return true;
}

/* Reads shard s and its record; the range from "samples". */
static int load(struct shard *s)
{
	struct em_read_opts ro;
	struct em_image_meta meta;
	struct em_diag d;
	em_read_opts_init(&ro);
	em_diag_init(&d);
	enum em_err e = em_io_load(s->path, &ro, &s->img, &meta, &d);
	if (e != EM_OK)
		return cli_diag_error(&d, s->path, e);
	if (!*meta.bake) {
		em_error("'%s': no bake record: not a file of envmap bake", s->path);
		return EM_EXIT_FAIL;
	}
	em_diag_init(&d);
	if (em_bake_meta_parse(meta.bake, &s->rec, &d) != EM_OK) {
		em_error("'%s': bad bake record: %s", s->path, d.error.text);
		return EM_EXIT_FAIL;
	}
	const char *budget = em_bake_meta_get(&s->rec, "noise") ? "--noise"
			     : em_bake_meta_get(&s->rec, "time") ? "--time" : NULL;
	if (budget) {
		em_error("'%s': baked with %s, which stops at other samples in each "
			 "texel: not a shard", s->path, budget);
		return EM_EXIT_FAIL;
	}
	const char *r = em_bake_meta_get(&s->rec, "samples"), *plus = r ? strchr(r, '+') : NULL;
	char a[24];
	uint64_t first, count;
	if (!plus || (size_t)(plus - r) >= sizeof a ||
	    (memcpy(a, r, (size_t)(plus - r)), a[plus - r] = '\0', !parse_u(a, UINT32_MAX, &first)) ||
	    !parse_u(plus + 1, EM_BAKE_SPP_MAX, &count) || count == 0) {
		em_error("'%s': bad bake record: samples '%s'", s->path, r ? r : "");
		return EM_EXIT_FAIL;
	}
	s->first = (uint32_t)first;
	s->count = (uint32_t)count;
	return EM_EXIT_OK;
}

/* The first's geometry, spp and seed from its record; the image sizes. */
static int check_geom(const struct merge *m, struct em_layout_geom *g,
		      struct em_progressive_opts *po)
{
	const struct shard *s = m->s;
	enum em_layout l;
	uint64_t size, spp, seed;
	const char *ln = em_bake_meta_get(&s->rec, "layout");
	if (!ln || em_layout_parse(ln, &l) != EM_OK ||
	    !parse_u(em_bake_meta_get(&s->rec, "size"), EM_LAYOUT_MAX_SIZE, &size) ||
	    em_layout_geom_init(g, l, (int)size) != EM_OK ||
	    !parse_u(em_bake_meta_get(&s->rec, "spp"), EM_BAKE_SPP_MAX, &spp) || spp == 0 ||
	    !parse_u(em_bake_meta_get(&s->rec, "seed"), INT64_MAX, &seed)) {
		em_error("'%s': bad bake record: its layout, size, spp or seed", s->path);
		return EM_EXIT_FAIL;
	}
	em_bake_driver_opts((uint32_t)spp, seed, po);
	for (int i = 0; i < m->n; i++)
		if (m->s[i].img.width != g->width || m->s[i].img.height != g->height) {
			em_error("'%s': %dx%d, but its record says %s size %d (%dx%d)",
				 m->s[i].path, m->s[i].img.width, m->s[i].img.height, ln,
				 g->size, g->width, g->height);
			return EM_EXIT_FAIL;
		}
	return EM_EXIT_OK;
}

static int by_first(const void *a, const void *b)
{
	const struct shard *x = a, *y = b;
	return x->first < y->first ? -1 : x->first > y->first;
}

/* Every shard's record against the first's. */
static int check_records(const struct merge *m)
{
	for (int i = 1; i < m->n; i++) {
		const char *k = em_bake_meta_mismatch(&m->s[0].rec, &m->s[i].rec);
		if (k) {
			const char *a = em_bake_meta_get(&m->s[i].rec, k);
			const char *b = em_bake_meta_get(&m->s[0].rec, k);
			em_error("'%s': %s %s, but '%s' has %s %s", m->s[i].path, k,
				 a ? a : "(none)", m->s[0].path, k, b ? b : "(none)");
			return EM_EXIT_FAIL;
		}
	}
	return EM_EXIT_OK;
}

/* The ranges, sorted: 0 .. spp - 1, each sample once. */
static int check_ranges(struct merge *m, uint32_t spp)
{
	qsort(m->s, (size_t)m->n, sizeof *m->s, by_first);
	uint64_t next = 0;
	for (int i = 0; i < m->n; i++) {
		const struct shard *s = m->s + i;
		if (s->first < next) {
			em_error("'%s': samples %u+%u overlap those of '%s' (%u+%u)", s->path,
				 s->first, s->count, m->s[i - 1].path, m->s[i - 1].first,
				 m->s[i - 1].count);
			return EM_EXIT_FAIL;
		}
		if (s->first > next) {
			em_error("'%s': samples %llu..%u, before its own, are in no shard",
				 s->path, (unsigned long long)next, s->first - 1);
			return EM_EXIT_FAIL;
		}
		next = (uint64_t)s->first + s->count;
	}
	if (next != spp) {
		em_error("'%s': samples %llu..%u, after its own, are in no shard",
			 m->s[m->n - 1].path, (unsigned long long)next, spp - 1);
		return EM_EXIT_FAIL;
	}
	return EM_EXIT_OK;
}

static int run(struct merge *m)
{
	double t0 = em_clock_now();
	for (int i = 0; i < m->n; i++) {
		int rc = load(m->s + i);
		if (rc)
			return rc;
	}
	struct em_layout_geom g;
	struct em_progressive_opts po;
	int rc = check_records(m);
	if (!rc)
		rc = check_geom(m, &g, &po);
	if (!rc)
		rc = check_ranges(m, po.spp);
	if (rc)
		return rc;
	m->out.to_name = em_layout_name(g.layout);
	if ((rc = cli_output_check(&m->out, "merge", 1)))
		return rc;
	if (m->out.to != g.layout) /* a cube container's own order */
		return cli_usage_error("merge", "'%s': merge writes the shards' layout, %s",
				       m->out.path, em_layout_name(g.layout));
	/* the merged file's record: the whole range, mergeable again */
	struct em_bake_meta rec = m->s[0].rec;
	char text[EM_META_BAKE];
	if (em_bake_meta_set(&rec, "shard", "1/1") != EM_OK ||
	    em_bake_meta_set(&rec, "samples", "0+%u", po.spp) != EM_OK ||
	    em_bake_meta_format(&rec, text, sizeof text) >= sizeof text) {
		em_error("'%s': the bake's record does not fit", m->out.path);
		return EM_EXIT_FAIL;
	}
	m->out.wo.bake = text;
	double t1 = em_clock_now();
	uint32_t *first = malloc((size_t)m->n * sizeof *first);
	uint32_t *count = malloc((size_t)m->n * sizeof *count);
	const float **in = malloc((size_t)m->n * sizeof *in);
	if (!first || !count || !in) {
		free(first);
		free(count);
		free(in);
		em_error("'%s': %s", m->out.path, em_err_str(EM_ERR_NOMEM));
		return EM_EXIT_FAIL;
	}
	for (int i = 0; i < m->n; i++) {
		first[i] = m->s[i].first;
		count[i] = m->s[i].count;
		in[i] = m->s[i].img.px;
	}
	em_progressive_combine(&g, &po, m->n, first, count, in, m->s[0].img.px);
	free(first);
	free(count);
	free(in);
	double t2 = em_clock_now();
	struct em_rows rows;
	em_rows_from_image(&rows, &m->s[0].img);
	rc = cli_output_write_rows(&m->out, m->out.path, &g, &rows);
	if (rc)
		return rc;
	if (m->out.stats)
		fprintf(stderr, "envmap: stats: %d shards -> '%s' %dx%d, %u spp: read %.3f s, "
			"merge %.3f s, write %.3f s\n", m->n, m->out.path, g.width, g.height,
			po.spp, t1 - t0, t2 - t1, em_clock_now() - t2);
	if (m->json) {
		struct cli_json j;
		cli_json_init(&j, stdout);
		cli_json_object(&j, NULL);
		cli_json_str(&j, "output", m->out.path);
		cli_json_int(&j, "shards", m->n);
		cli_json_int(&j, "spp", po.spp);
		cli_json_str(&j, "layout", em_layout_name(g.layout));
		cli_json_int(&j, "size", g.size);
		cli_json_int(&j, "width", g.width);
		cli_json_int(&j, "height", g.height);
		cli_json_end(&j);
		if (!cli_stdout_ok())
			return EM_EXIT_FAIL;
	}
	return EM_EXIT_OK;
}

static int run_merge(int argc, char **argv)
{
	struct merge m;
	memset(&m, 0, sizeof m);
	cli_output_init(&m.out);
	m.s = calloc((size_t)(argc > 0 ? argc : 1), sizeof *m.s);
	if (!m.s) {
		em_error("merge: %s", em_err_str(EM_ERR_NOMEM));
		return EM_EXIT_FAIL;
	}
	enum cli_parsed st = cli_parse(&cli_cmd_merge, argc, argv, on_option, &m);
	int rc = st != CLI_RUN ? cli_parsed_exit(st)
		 : m.n == 0 ? cli_usage_error("merge", "merge: no shards given")
		 : !m.out.path ? cli_usage_error("merge", "merge: -o OUT is required")
		 : run(&m);
	for (int i = 0; i < m.n; i++)
		em_image_release(&m.s[i].img);
	free(m.s);
	return rc;
}
