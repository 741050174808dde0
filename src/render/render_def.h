/* render_def.h: the renderer's private state, shared by render.c (the
 * object, the camera's rays, the pixel loop) and render_shade.c (the
 * environment-mapped materials, the proxy, the map as a distant light). */
#ifndef ENVMAP_RENDER_DEF_H
#define ENVMAP_RENDER_DEF_H

#include "envmap/prefilter.h"
#include "envmap/resample.h"
#include "envmap/render.h"
#include "envmap/scene.h"

/* entries of the split sum's DFG over n.v, for the material's roughness */
#define EM_RENDER_DFG_N 64

struct em_render {
	struct em_render_opts o;
	const struct em_sampler *map;   /* not owned */
	const struct em_bake *scene;    /* not owned */
	const struct em_mesh *mesh;     /* not owned; NULL: the unit ball */
	struct em_scene *bvh;           /* the mesh, moved into the unit ball */
	struct em_vec3 mesh_centre;     /* unit-ball p = (mesh p - centre) * mesh_scale */
	double mesh_scale;
	struct em_sampler *level;       /* GGX: the prefiltered level; Lambert:
					 * E / pi; NULL: the map itself */
	double dfg[EM_RENDER_DFG_N][2]; /* GGX: scale and bias at n.v = (i + 1/2) / N */
	struct em_render_base *shared;  /* not owned; NULL: no sharing */
	struct em_render_row *slots;    /* an OpenMP thread's row buffers, by its
					 * number; allocated by its first band */
	int nslots;
};

/* A prefilter base of a map kept for its other renders (a preview's ggx
 * 0.25 and lambert balls read the same face-128 base): the first render
 * that needs one of the map itself stores it; the holder frees b
 * (em_prefilter_base_free). */
struct em_render_base {
	int face;
	struct em_prefilter_base *b;
};

/* em_render_create over map as a distant light, o.light EM_LIGHT_MAP, the
 * unit ball, sharing a prefilter base through *shared (not NULL). */
enum em_err em_render_create_shared(struct em_render **out, const struct em_render_opts *o,
				    const struct em_sampler *map,
				    struct em_render_base *shared);

/* src resampled (area filter) into a cube of face `face` (the faces
 * layout), as a sampler, with its pyramid when mips. */
enum em_err em_render_cube(const struct em_source *src, int face, bool mips,
			   struct em_sampler **out);

/* Builds r->level and r->dfg for r->o.mat (EM_LIGHT_MAP only). */
enum em_err em_render_shade_init(struct em_render *r);
/* Frees r->level; NULL-safe on the fields. */
void em_render_shade_release(struct em_render *r);

/* What the environment-mapped shading reads for a pixel: one lookup of
 * sampler s (filter f) along d over footprint fp, times k; s NULL: none.
 * The pixel loop gathers a row's taps and reads each sampler's at once
 * (em_sampler_sample_n fetches their texels ahead). */
struct em_render_tap {
	const struct em_sampler *s;
	enum em_filter f;
	struct em_vec3 d;
	float fp;
	double k[3];
};

/* The environment-mapped shading at scene point p (unit normal n facing
 * the viewer, wo towards it, refl the mirror direction, fp the solid
 * angle of refl's pixel cone), as a tap. */
void em_render_shade_map(const struct em_render *r, struct em_vec3 p, struct em_vec3 n,
			 struct em_vec3 wo, struct em_vec3 refl, double fp,
			 struct em_render_tap *tap);

/* The lookup direction of a ray from scene point p along d: d itself, or
 * with the proxy, from the probe point (o.origin) to where the ray leaves
 * the box (Lagarde and Zanuttini 2012). */
struct em_vec3 em_render_parallax(const struct em_render *r, struct em_vec3 p,
				  struct em_vec3 d);

/* em_truth_radiance_fn over the map as a distant light (ctx: the
 * renderer), bilinear at full resolution, through the proxy if any. */
void em_render_map_radiance(const void *ctx, struct em_vec3 org, struct em_vec3 dir,
			    uint64_t key, uint32_t index, uint32_t dim0, double L[3]);

#endif
