/* preview.c: a map's row of a contact sheet: the balls an HDRI site
 * shows (mirror, two glossy, diffuse) and the map itself as a cross. */
#include <string.h>

#include "envmap/resample.h"
#include "render_def.h"

const char *const em_preview_labels[EM_PREVIEW_TILES] = {
	"mirror", "ggx 0.25", "ggx 0.5", "lambert", "hcross",
};

static const char *const materials[EM_PREVIEW_TILES - 1] = {
	"mirror", "ggx:0.25", "ggx:0.5", "lambert",
};

/* The cross, as high as a ball (a face a third of that). */
static enum em_err cross(const struct em_sampler *map, const struct em_render_opts *o,
			 struct em_image *out)
{
	struct em_layout_geom g;
	struct em_image_source ctx;
	struct em_source src;
	struct em_resample_opts ro;
	int face = o->view.height / 3 > 0 ? o->view.height / 3 : 1;
	enum em_err e = em_layout_geom_init(&g, EM_LAYOUT_HCROSS, face);
	if (e != EM_OK)
		return e;
	em_source_image(&src, &ctx, map, EM_FILTER_AREA);
	em_resample_opts_init(&ro);
	ro.scale = o->scale;
	return em_resample(&src, &g, &ro, out);
}

/* A small ball's irradiance: face 32, a quarter of the default's work,
 * 1.26% worst against the brute force where face 64 is 0.51% (on
 * city_128x64_dwab.exr, as render_shade.c notes). */
#define PREVIEW_LAMBERT_FACE 32

enum em_err em_render_preview(const struct em_sampler *map,
			      const struct em_render_opts *o, enum em_tonemap t,
			      struct em_image tiles[EM_PREVIEW_TILES])
{
	memset(tiles, 0, EM_PREVIEW_TILES * sizeof *tiles);
	/* every ball reads one cube as fine as the balls show, made once */
	struct em_sampler *cube = NULL;
	struct em_image_source ictx;
	struct em_source src;
	int face = o->view.height / 2 > 8 ? o->view.height / 2 : 8;
	struct em_render_base base = { 0, NULL };
	enum em_err e = EM_OK;
	if (face < em_layout_face_size(em_sampler_geom(map))) {
		em_source_image(&src, &ictx, map, EM_FILTER_AREA);
		e = em_render_cube(&src, face, true, &cube);
	}
	for (int k = 0; k < EM_PREVIEW_TILES - 1 && e == EM_OK; k++) {
		struct em_render_opts ok = *o;
		struct em_render *r = NULL;
		em_mat_parse(materials[k], &ok.mat);
		memcpy(ok.mat.color, o->mat.color, sizeof ok.mat.color);
		ok.light = EM_LIGHT_MAP;
		ok.face = ok.mat.kind == EM_MAT_LAMBERT ? PREVIEW_LAMBERT_FACE : 0;
		e = em_render_create_shared(&r, &ok, cube ? cube : map, &base);
		if (e == EM_OK)
			e = em_render_image(r, &tiles[k]);
		em_render_free(r);
	}
	em_prefilter_base_free(base.b);
	em_sampler_free(cube);
	if (e == EM_OK)
		e = cross(map, o, &tiles[EM_PREVIEW_TILES - 1]);
	for (int k = 0; k < EM_PREVIEW_TILES && e == EM_OK; k++)
		em_tonemap_rgba(t, tiles[k].px, tiles[k].px,
				(size_t)tiles[k].width * (size_t)tiles[k].height);
	return e;
}
