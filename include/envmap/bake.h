/* bake.h: a scene as a radiance source (a keyed source for the sample
 * driver, progressive.h): rays from a probe point through an Embree BVH,
 * shaded as albedo, normal, distance or path-traced radiance. Textures
 * (map_Kd, map_Ke) are read through io.c; the background is a colour or
 * a map. And the record a bake leaves in its file (em_bake_meta), which
 * tells whether shards can be merged. */
#ifndef ENVMAP_BAKE_H
#define ENVMAP_BAKE_H

#include <stdbool.h>
#include <stdint.h>

#include "envmap/diag.h"
#include "envmap/obj.h"
#include "envmap/progressive.h"
#include "envmap/sample.h"

enum em_shade { EM_SHADE_PATH = 0, EM_SHADE_ALBEDO, EM_SHADE_NORMAL, EM_SHADE_DISTANCE };

/* "path", "albedo", "normal", "distance"; EM_ERR_INVALID otherwise. */
enum em_err em_shade_parse(const char *name, enum em_shade *out);
/* The name of s, as em_shade_parse reads it ("?" for none). */
const char *em_shade_name(enum em_shade s);

/* Ranges of the options (em_bake_opts_check; the CLI's --spp,
 * --max-bounces, --rr-depth). */
#define EM_BAKE_SPP_MIN 1
#define EM_BAKE_SPP_MAX (1 << 20)
#define EM_BAKE_BOUNCES_MIN 1
#define EM_BAKE_BOUNCES_MAX 1024
#define EM_BAKE_RR_DEPTH_MIN 0
#define EM_BAKE_RR_DEPTH_MAX 1024

struct em_bake_opts {
	enum em_shade shade;             /* EM_SHADE_PATH */
	struct em_vec3 origin;           /* the probe point, when origin_set */
	bool origin_set;                 /* false: the centre of the mesh's bounds */
	int spp;                         /* samples per texel (the sequence's
					  * first spp points); 0: the shade's
					  * default, 16 for path, 4 otherwise */
	int max_bounces;                 /* a path ends after this many surface
					  * interactions: 64 */
	int rr_depth;                    /* Russian roulette from this bounce on:
					  * 3 (0: from the first) */
	uint64_t seed;                   /* 1 */
	float background[3];             /* radiance of escaping rays (black) ... */
	const struct em_sampler *bg_map; /* ... or this map's (bilinear); not owned */
	int64_t max_texels;              /* textures bigger are refused; <= 0: default */
};

/* The defaults, as noted above. */
void em_bake_opts_init(struct em_bake_opts *o);
/* EM_OK, or EM_ERR_RANGE / EM_ERR_INVALID with the rule broken in d's
 * error ("spp -1 out of range 1..1048576"; d may be NULL); em_bake_create
 * checks too. */
enum em_err em_bake_opts_check(const struct em_bake_opts *o, struct em_diag *d);

struct em_bake;

/* Builds the BVH and light list of mesh and reads its textures. The
 * baker reads mesh's triangles, normals, texture coordinates and
 * materials while shading: mesh must outlive it. A texture that cannot be
 * read is a warning (file: its path; the material's plain colour is used)
 * appended to d (may be NULL; em_diag_init it first); on failure d's
 * error says why, without a file (the CLI names the scene). */
enum em_err em_bake_create(struct em_bake **out, const struct em_mesh *mesh,
			   const struct em_bake_opts *o, struct em_diag *d);
/* NULL-safe. */
void em_bake_free(struct em_bake *b);

/* The source for em_progressive_run; b must outlive it. Its context is
 * the const baker; tracing only adds to the ray counters (separately
 * allocated atomics, the one shared update progressive.h allows).
 * Primary rays go to Embree as coherent packets of up to 64. */
void em_bake_source(const struct em_bake *b, struct em_keyed_source *src);
/* The samples per texel o asks for: its spp, or the default of its shade
 * mode (16 for path, 4 otherwise). */
uint32_t em_bake_opts_spp(const struct em_bake_opts *o);
/* Driver options for a bake of spp samples per texel with seed:
 * em_progressive_opts_init, then spp, seed, and centre for a bake of 1
 * spp (one ray through each texel's centre); what merge rebuilds from a
 * shard's record too. The caller sets first, noise, seconds, scale and
 * progress after. */
void em_bake_driver_opts(uint32_t spp, uint64_t seed, struct em_progressive_opts *po);
/* em_bake_driver_opts for b's own spp (em_bake_opts_spp) and seed. */
void em_bake_progressive_opts(const struct em_bake *b, struct em_progressive_opts *po);

/* Radiance arriving at org from unit direction dir, path-traced (as the
 * bake's path shading, whatever o.shade is) through b's scene, its
 * background and lights, with sample `index` of the sequence keyed by key
 * (qmc.h), drawing dimensions dim0 and up (those below are the caller's:
 * its own footprint, its own BSDF sample). For renderers that trace from
 * points other than the probe. Adds to the ray counters only. The bake's
 * own texels use dim0 = EM_BAKE_QMC_DIM (0 and 1: the footprint). */
#define EM_BAKE_QMC_DIM 2
void em_bake_trace(const struct em_bake *b, struct em_vec3 org, struct em_vec3 dir,
		   uint64_t key, uint32_t index, uint32_t dim0, double L[3]);

/* The probe point (origin_set or the centre of the mesh's bounds). */
struct em_vec3 em_bake_origin(const struct em_bake *b);

/* Emissive triangles; BVH build seconds; rays traced so far (all kinds). */
size_t em_bake_emitters(const struct em_bake *b);
double em_bake_build_seconds(const struct em_bake *b);
uint64_t em_bake_rays(const struct em_bake *b);
uint64_t em_bake_primary_rays(const struct em_bake *b); /* for progress */
/* ---- the record of a bake (shards and their merge) ----
 * A line of "key=value" words, one space apart: what made the file. The
 * bake writes it into its output (io.h's envmapBake); merge combines
 * files whose records agree on every key but "shard" (K/N) and
 * "samples" (FIRST+COUNT, the sample indices the file holds). */
#define EM_BAKE_META_KEYS 24
#define EM_BAKE_META_KEY 24   /* longest key + 1 */
#define EM_BAKE_META_VALUE 96 /* longest value + 1 */
struct em_bake_meta {
	int n;
	struct {
		char key[EM_BAKE_META_KEY], value[EM_BAKE_META_VALUE];
	} kv[EM_BAKE_META_KEYS];
};

/* Empties m. */
void em_bake_meta_init(struct em_bake_meta *m);
/* Reads text: keys of [a-z0-9-], values of printable ASCII but space,
 * each key once. EM_ERR_FORMAT with the reason in d's error ("word 3:
 * no '='"; d may be NULL); m then holds the words before it. */
enum em_err em_bake_meta_parse(const char *text, struct em_bake_meta *m,
			       struct em_diag *d);
/* key's value, or NULL. */
const char *em_bake_meta_get(const struct em_bake_meta *m, const char *key);
/* Sets key (replacing its value) to the printf-formatted value;
 * EM_ERR_RANGE when key or value is too long or m is full (m unchanged). */
enum em_err em_bake_meta_set(struct em_bake_meta *m, const char *key,
			     const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* m as text into buf (n bytes, NUL-terminated, cut to fit); returns the
 * whole text's length, as snprintf does. */
size_t em_bake_meta_format(const struct em_bake_meta *m, char *buf, size_t n);
/* The first key, other than shard and samples, whose value differs in a
 * and b (or that only one has), or NULL when they agree. */
const char *em_bake_meta_mismatch(const struct em_bake_meta *a,
				  const struct em_bake_meta *b);
/* Sets b's part of the record: scene (a hash of the resolved mesh, its
 * materials and texture texels), origin, seed, shade, max-bounces,
 * rr-depth and background (the colour, or a hash of the map's layout and
 * texels). EM_ERR_RANGE if m is full. */
enum em_err em_bake_describe(const struct em_bake *b, struct em_bake_meta *m);

/* Fraction of n probe directions (a fixed sphere of rays) that hit a
 * back face first: near 1 when the origin is inside a closed object. */
double em_bake_backface_fraction(const struct em_bake *b, int n);

#endif
