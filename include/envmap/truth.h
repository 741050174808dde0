/* truth.h: the reference a renderer's environment-mapped shading is
 * measured against: a surface point's outgoing radiance estimated by
 * Monte Carlo over the radiance arriving along rays, which the caller
 * supplies (a ray-traced scene through em_bake_trace, or a distant map:
 * the split sum's own reference). */
#ifndef ENVMAP_TRUTH_H
#define ENVMAP_TRUTH_H

#include <stdint.h>

#include "envmap/err.h"
#include "envmap/vec.h"

enum em_mat_kind { EM_MAT_MIRROR = 0, EM_MAT_LAMBERT, EM_MAT_GGX };

struct em_mat {
	enum em_mat_kind kind;
	double roughness; /* GGX: perceptual, 0..1, alpha = r^2 (prefilter.h) */
	double color[3];  /* mirror: reflectance; lambert: albedo; GGX: F0
			   * (Schlick, f90 = 1); 1, 1, 1 by default */
};

/* "mirror", "lambert", "ggx:R" (R in 0..1); color 1, 1, 1.
 * EM_ERR_INVALID (unknown name), EM_ERR_RANGE (R outside 0..1). */
enum em_err em_mat_parse(const char *s, struct em_mat *out);

/* Radiance arriving at org from unit direction dir, for sample index of
 * the sequence keyed by key (qmc.h), the callee drawing dimensions dim0
 * and up. Called concurrently: must not modify shared state. */
typedef void (*em_truth_radiance_fn)(const void *ctx, struct em_vec3 org,
				     struct em_vec3 dir, uint64_t key,
				     uint32_t index, uint32_t dim0, double L[3]);

/* The qmc dimensions a lambert or GGX sample draws before f's. */
#define EM_TRUTH_DIMS 2

/* Outgoing radiance towards wo (unit, from p to the viewer) at point p
 * with unit normal n (facing wo) for material m, the mean of samples
 * index0 .. index0 + spp - 1 of the sequence keyed by key, the shading
 * drawing its own dimensions from dim0 and passing the ones above them
 * to f: mirror, one ray along the reflection of -wo (spp is then only
 * the count of f's own samples); lambert, cosine-weighted directions;
 * GGX, the full microfacet BRDF (D, height-correlated Smith G, Schlick F,
 * as dfg.h integrates it) times n.l, importance-sampled by the visible
 * normals (Heitz 2018: weights F G2 / G1, at most 1). Lambert and GGX
 * draw EM_TRUTH_DIMS dimensions (f gets dim0 + EM_TRUTH_DIMS), the
 * mirror none (f gets dim0). GGX seen from behind (n.wo <= 0) and spp 0
 * give black; a GGX sample below the horizon counts as black without
 * calling f. */
void em_truth_shade(const struct em_mat *m, em_truth_radiance_fn f, const void *ctx,
		    struct em_vec3 p, struct em_vec3 n, struct em_vec3 wo,
		    uint64_t key, uint32_t index0, uint32_t spp, uint32_t dim0,
		    double out[3]);

#endif
