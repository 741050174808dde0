/* scene.h: ray queries against a triangle mesh (scene_embree.c, the only
 * user of Embree 3). Rays are float, in the mesh's units and frame; a
 * batch of coherent rays (the texels of a probe, from one origin) is
 * traced in 16-wide packets, incoherent ones one by one. */
#ifndef ENVMAP_SCENE_H
#define ENVMAP_SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "envmap/err.h"
#include "envmap/obj.h"
#include "envmap/vec.h"

struct em_scene;

struct em_ray {
	float org[3], dir[3]; /* dir need not be unit length; t is in its units */
	float tnear, tfar;
};

struct em_hit {
	float t;       /* INFINITY on a miss */
	uint32_t tri;  /* triangle index of the mesh (valid on a hit) */
	float u, v;    /* barycentrics: p = (1 - u - v) p0 + u p1 + v p2 */
	float ng[3];   /* geometric normal (p1 - p0) x (p2 - p0), not unit */
};

/* Builds the BVH (RTC_BUILD_QUALITY_HIGH) over m's triangles; m must
 * outlive nothing: the vertices are copied. Embree's own errors come back
 * through detail. EM_ERR_INVALID (no triangles), EM_ERR_NOMEM,
 * EM_ERR_FORMAT (Embree refused). */
enum em_err em_scene_build(struct em_scene **out, const struct em_mesh *m,
			   char *detail, size_t detail_len);
/* NULL-safe. */
void em_scene_free(struct em_scene *s);
/* Seconds the BVH build took. */
double em_scene_build_seconds(const struct em_scene *s);

/* Closest hits of n rays; coherent: trace them in packets of 16 (the
 * probe's primary rays), else one by one. Thread-safe; sets the calling
 * thread's FTZ/DAZ as Embree asks. */
void em_scene_intersect(const struct em_scene *s, int n,
			const struct em_ray *rays, struct em_hit *hits,
			bool coherent);
/* True when anything lies on the ray between tnear and tfar (shadow
 * rays). */
bool em_scene_occluded(const struct em_scene *s, const struct em_ray *ray);
/* The closest hit of one incoherent ray from org along dir (tnear 0,
 * tfar infinite), as em_scene_intersect traces the float of each
 * coordinate: the same hit, without the caller's struct em_ray in memory
 * between (Embree's wide loads of just-stored floats stalled: 3% of a
 * bake's time). */
void em_scene_intersect1(const struct em_scene *s, struct em_vec3 org, struct em_vec3 dir,
			 struct em_hit *h);

#endif
