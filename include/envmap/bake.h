/* bake.h: a scene as a radiance source (an em_source for the resampler):
 * rays from a probe point through an Embree BVH, shaded as albedo,
 * normal, distance or path-traced radiance. Textures (map_Kd, map_Ke) are
 * read through io.c; the background is a colour or a map. */
#ifndef ENVMAP_BAKE_H
#define ENVMAP_BAKE_H

#include <stdint.h>

#include "envmap/obj.h"
#include "envmap/resample.h"
#include "envmap/sample.h"

enum em_shade { EM_SHADE_PATH = 0, EM_SHADE_ALBEDO, EM_SHADE_NORMAL, EM_SHADE_DISTANCE };

/* "path", "albedo", "normal", "distance"; EM_ERR_INVALID otherwise. */
enum em_err em_shade_parse(const char *name, enum em_shade *out);

struct em_bake_opts {
	enum em_shade shade;
	double origin[3];
	int bounces;                     /* Russian roulette starts after these */
	uint64_t seed;
	float background[3];             /* radiance of escaping rays ... */
	const struct em_sampler *bg_map; /* ... or this map's (bilinear); not owned */
	int64_t max_texels;              /* textures bigger are refused; <= 0: default */
};

#define EM_BAKE_WARN_MAX 16
#define EM_BAKE_WARN_LEN 200

struct em_bake;

/* Builds the BVH and light list of mesh (not needed afterwards) and reads
 * its textures; a texture that cannot be read is a warning (the material's
 * plain colour is used) in warn[] (count in *nwarn). */
enum em_err em_bake_create(struct em_bake **out, const struct em_mesh *mesh,
			   const struct em_bake_opts *o,
			   char warn[][EM_BAKE_WARN_LEN], int *nwarn,
			   char *detail, size_t detail_len);
/* NULL-safe. */
void em_bake_free(struct em_bake *b);

/* The source for em_resample / em_resample_stream; b must outlive it. */
void em_bake_source(struct em_bake *b, struct em_source *src);

/* Emissive triangles; BVH build seconds; rays traced so far (all kinds). */
size_t em_bake_emitters(const struct em_bake *b);
double em_bake_build_seconds(const struct em_bake *b);
uint64_t em_bake_rays(const struct em_bake *b);
uint64_t em_bake_primary_rays(const struct em_bake *b); /* for progress */
/* Fraction of n probe directions (a fixed sphere of rays) that hit a
 * back face first: near 1 when the origin is inside a closed object. */
double em_bake_backface_fraction(const struct em_bake *b, int n);

#endif
