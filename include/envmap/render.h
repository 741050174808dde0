/* render.h: an environment map seen on an object (the unit ball or a
 * mesh) through a camera: mirror, GGX and Lambert shading from the map
 * (the split sum, prefilter.h and dfg.h), a Monte Carlo reference of the
 * same shading over the map, or the ray-traced truth inside a scene
 * (truth.h over em_bake_trace), with an optional parallax-correcting box
 * proxy (Lagarde and Zanuttini 2012).
 *
 * The camera frame (docs/conventions.md, "The render camera"): the
 * object sits at the origin, inside the unit ball. The view direction is
 *
 *   f = (sin(yaw) cos(pitch), sin(pitch), -cos(yaw) cos(pitch))
 *
 * (degrees): yaw 0, pitch 0 looks along -Z from +Z, yaw 90 looks at +X,
 * pitch 90 straight up; right = (cos(yaw), 0, sin(yaw)) and up =
 * right x f, so the default image has +X to the right and +Y up, as the
 * sphere layout. ortho: parallel rays along f through the plane of the
 * origin, the image's height spanning -1..1 (the ball's disc touches the
 * top and bottom edges, and the side edges of a square image: the
 * sphere map's framing). persp:FOV: a pinhole at -dist f, FOV the
 * vertical field of view; dist 0 frames the ball (its silhouette touches
 * the top and bottom edges: dist = 1 / sin(FOV / 2)). */
#ifndef ENVMAP_RENDER_H
#define ENVMAP_RENDER_H

#include <stdbool.h>
#include <stdint.h>

#include "envmap/bake.h"
#include "envmap/err.h"
#include "envmap/image.h"
#include "envmap/obj.h"
#include "envmap/sample.h"
#include "envmap/tonemap.h"
#include "envmap/truth.h"
#include "envmap/vec.h"

enum em_camera_kind { EM_CAMERA_ORTHO = 0, EM_CAMERA_PERSP };

struct em_camera {
	enum em_camera_kind kind; /* EM_CAMERA_ORTHO */
	double fov;               /* persp: vertical, degrees, in (0, 180) */
	double yaw, pitch;        /* degrees; pitch in -90..90 */
	double dist;              /* persp: the eye's distance from the origin
				   * (> 1: outside the ball); 0: framing */
};

/* ortho, yaw 0, pitch 0, dist 0. */
void em_camera_init(struct em_camera *c);
/* "ortho" or "persp:FOV" into c's kind and fov (the view is kept).
 * EM_ERR_INVALID (another name), EM_ERR_RANGE (FOV outside (0, 180)). */
enum em_err em_camera_parse(const char *s, struct em_camera *c);

/* A camera over a w x h image, ready for rays. */
struct em_view {
	struct em_vec3 eye, fwd, right, up;
	double half_w, half_h; /* ortho: of the window, in world units;
				* persp: tangents of the half angles */
	bool ortho;
	int width, height;
};

/* EM_ERR_RANGE for a FOV outside (0, 180), a pitch outside -90..90, a
 * dist in (0, 1] (the eye inside the ball) or not finite, a size below 1. */
enum em_err em_view_init(struct em_view *v, const struct em_camera *c, int w, int h);
/* The primary ray through continuous image position (x, y) (pixels, row
 * 0 at the top: layout.h's convention): origin and unit direction. */
void em_view_ray(const struct em_view *v, double x, double y, struct em_vec3 *org,
		 struct em_vec3 *dir);

enum em_background { EM_BG_MAP = 0, EM_BG_NONE, EM_BG_COLOR };

/* Where the object's incoming light comes from. */
enum em_light {
	EM_LIGHT_MAP = 0, /* the map, environment-mapped (split sum) */
	EM_LIGHT_REFERENCE, /* the map as a distant light, by Monte Carlo
			     * (em_truth_shade, bilinear at full resolution) */
	EM_LIGHT_SCENE,   /* a scene, ray-traced (em_truth_shade over
			   * em_bake_trace): the truth */
};

struct em_render_opts {
	struct em_view view;
	struct em_mat mat;
	enum em_light light;
	enum em_background bg;  /* EM_BG_MAP: the map (or the scene) along
				 * each primary ray */
	float bg_rgb[3];        /* EM_BG_COLOR */
	float scale;            /* radiance factor (exposure): 1 */
	/* The object in scene units: centre origin, radius (1): what the
	 * truth traces from, and the proxy's frame. */
	struct em_vec3 origin;
	double radius;
	bool proxy;             /* parallax correction against the box ... */
	double box_min[3], box_max[3]; /* ... (scene units), the map's probe
				        * point being origin */
	int spp;                /* reference and truth: samples a pixel (64) */
	uint64_t seed;          /* of the pixels' sequences (1) */
	int face;               /* the prefiltered level's face edge; 0: GGX's
				 * by roughness (2 texels across the lobe,
				 * 8..256, at most the input's face),
				 * Lambert's 64 */
};

/* Defaults as noted; view of em_camera_init at 512 x 512. */
void em_render_opts_init(struct em_render_opts *o);

struct em_render;

/* What o's material and light need: for EM_LIGHT_MAP the prefiltered
 * level (GGX) or the irradiance (Lambert) of map, built here. map (with
 * its pyramid) is read while rendering, and as the background: it must
 * outlive r; NULL only with EM_LIGHT_SCENE. mesh: the object (NULL: the
 * unit ball), centred on its bounds and scaled into the unit ball, with
 * its shading normals where it has them; read while rendering. scene:
 * the truth's baker (EM_LIGHT_SCENE), not owned. EM_ERR_INVALID (a
 * missing map or scene, a mesh without triangles), EM_ERR_RANGE,
 * EM_ERR_NOMEM, EM_ERR_FORMAT (the ray tracer refused the mesh). */
enum em_err em_render_create(struct em_render **out, const struct em_render_opts *o,
			     const struct em_sampler *map, const struct em_mesh *mesh,
			     const struct em_bake *scene);
/* NULL-safe. */
void em_render_free(struct em_render *r);

/* The image (allocated here, the view's size; em_image_release): linear
 * radiance times scale, alpha 1 on the object and on a map or colour
 * background, 0 where the background is none. Threads over rows; the
 * same bits with any number of threads. EM_ERR_NOMEM. */
enum em_err em_render_image(struct em_render *r, struct em_image *out);
/* Rows y0 .. y0 + n - 1 of that image into buf (n rows of RGBA floats),
 * the same bits: for a writer that pulls bands (em_rows_stream_open),
 * encoding one band while the next renders. One call at a time on r (its
 * threads' buffers are r's). EM_ERR_RANGE, EM_ERR_NOMEM. */
enum em_err em_render_rows(struct em_render *r, int y0, int n, float *buf);

/* ---- previews: what --sheet shows of a map ---- */

/* mirror, ggx 0.25, ggx 0.5 and lambert balls, and the map as a cross */
#define EM_PREVIEW_TILES 5
extern const char *const em_preview_labels[EM_PREVIEW_TILES];

/* The tiles of map (with its pyramid): the four balls through o's view,
 * background and scale (its material and light replaced, albedo kept;
 * read from the map brought down to a cube as fine as a ball shows, its
 * face half the ball's height, the sphere map's equivalent; the Lambert
 * ball's irradiance at face 32) and the map as an hcross as high as a
 * ball, each display-referred:
 * radiance times o->scale through tone curve t (alpha kept), as
 * sheet.h's tiles are. tiles[k] allocated here (em_image_release each,
 * also after a failure). EM_ERR_NOMEM, EM_ERR_RANGE. */
enum em_err em_render_preview(const struct em_sampler *map,
			      const struct em_render_opts *o, enum em_tonemap t,
			      struct em_image tiles[EM_PREVIEW_TILES]);

#endif
