/* sample_build.c: a sampler over an image: its planes (a cross's faces
 * read in place), coverage in alpha and the mip pyramid. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "envmap/cube.h"
#include "envmap/sample.h"
#include "sampler_def.h"

static void face_views(struct em_sampler *s)
{
	const struct em_layout_geom *g = &s->g;
	int n = g->size;
	for (int f = 0; f < 6; f++) {
		double x[3], y[3];
		for (int k = 0; k < 3; k++) {
			double a = face_coord(s, 0, k == 1, n), b = face_coord(s, 0, k == 2, n);
			em_layout_face_to_pos(g, f, a, b, &x[k], &y[k]);
		}
		int c0 = (int)floor(x[0]), r0 = (int)floor(y[0]);
		struct plane *p = &s->pl[f][0];
		p->o = em_image_at(&s->img, c0, r0);
		p->w = p->h = n;
		p->kx = p->ky = 1.0;
		p->si = n > 1 ? 4 * ((ptrdiff_t)floor(x[1]) - c0 + ((ptrdiff_t)floor(y[1]) - r0) * g->width) : 4;
		p->sj = n > 1 ? 4 * ((ptrdiff_t)floor(x[2]) - c0 + ((ptrdiff_t)floor(y[2]) - r0) * g->width) : 4;
	}
}

/* Coverage in alpha, radiance premultiplied by it (0 or 1 here). */
static void set_coverage(struct em_sampler *s)
{
	const struct em_layout_geom *g = &s->g;
	if (s->kind == EM_KIND_CUBE) {
		for (int f = 0; f < 6; f++) {
			const struct plane *p = &s->pl[f][0];
			for (int j = 0; j < p->h; j++)
				for (int i = 0; i < p->w; i++)
					tx(p, i, j)[3] = 1.0f;
		}
		return;
	}
	#pragma omp parallel for schedule(static)
	for (int row = 0; row < g->height; row++)
		for (int col = 0; col < g->width; col++) {
			float *t = em_image_at(&s->img, col, row);
			struct em_vec3 d;
			if (s->kind != EM_KIND_DISC || em_layout_texel_to_dir(g, col, row, &d))
				t[3] = 1.0f;
			else
				t[0] = t[1] = t[2] = t[3] = 0.0f;
		}
}

/* texels of a level from which its filtering is shared by the threads */
#define MIPS_PARALLEL (1 << 16)

/* The pyramid by 2 x 2 box filtering. Level 0's coverage (alpha 1 where
 * it is not a disc) is set on the way, in the pass that reads it anyway:
 * one pass over a big input fewer than set_coverage. */
static enum em_err build_mips(struct em_sampler *s)
{
	bool opaque = s->kind != EM_KIND_DISC;
	for (int f = 0; f < s->nplanes; f++) {
		int k = 1;
		if (opaque && s->pl[f][0].w == 1 && s->pl[f][0].h == 1)
			tx(&s->pl[f][0], 0, 0)[3] = 1.0f;
		for (; k < MAX_LEVELS; k++) {
			const struct plane *src = &s->pl[f][k - 1];
			if (src->w == 1 && src->h == 1)
				break;
			int w = (src->w + 1) / 2, h = (src->h + 1) / 2;
			float *buf = em_big_alloc((size_t)w * (size_t)h * 4 * sizeof *buf);
			if (!buf)
				return EM_ERR_NOMEM;
			s->own[f][k] = buf;
			struct plane *dst = &s->pl[f][k];
			*dst = (struct plane){ buf, 4, 4 * (ptrdiff_t)w, w, h,
					       (double)w / s->pl[f][0].w,
					       (double)h / s->pl[f][0].h };
			/* a small level in the caller alone: a team costs more
			 * than its work, and its threads spin on after it */
			#pragma omp parallel for schedule(static) if ((size_t)w * (size_t)h >= MIPS_PARALLEL)
			for (int j = 0; j < h; j++)
				for (int i = 0; i < w; i++) {
					int i0 = 2 * i, j0 = 2 * j;
					int i1 = i0 + 1 < src->w ? i0 + 1 : i0;
					int j1 = j0 + 1 < src->h ? j0 + 1 : j0;
					float *a = tx(src, i0, j0), *b = tx(src, i1, j0);
					float *c = tx(src, i0, j1), *d = tx(src, i1, j1);
					float *o = tx(dst, i, j);
					if (k == 1 && opaque)
						a[3] = b[3] = c[3] = d[3] = 1.0f;
					for (int ch = 0; ch < 4; ch++)
						o[ch] = 0.25f * (a[ch] + b[ch] + c[ch] + d[ch]);
				}
		}
		if (f == 0 || k < s->levels)
			s->levels = k;
	}
	return EM_OK;
}

enum em_err em_sampler_create(struct em_sampler **out, struct em_image *img,
			      const struct em_layout_geom *g, bool mips)
{
	if (img->width != g->width || img->height != g->height)
		return EM_ERR_INVALID;
	struct em_sampler *s = calloc(1, sizeof *s);
	if (!s)
		return EM_ERR_NOMEM;
	s->g = *g;
	s->img = *img;
	s->levels = 1;
	s->kind = em_layout_kind(g->layout);
	s->endpoint = s->kind == EM_KIND_CUBE && em_layout_is_endpoint(g->layout);
	s->pole_cos = sin(EM_PI / (2 * g->height));
	s->texel_dlat_dlon = em_layout_latlong_texel_area(g);
	if (s->kind == EM_KIND_CUBE) {
		s->nplanes = 6;
		face_views(s);
	} else {
		s->nplanes = 1;
		s->pl[0][0] = (struct plane){ s->img.px, 4, 4 * (ptrdiff_t)g->width,
					      g->width, g->height, 1.0, 1.0 };
	}
	if (!mips || s->kind == EM_KIND_DISC)
		set_coverage(s); /* else build_mips does it */
	if (mips && build_mips(s) != EM_OK) {
		s->img.px = NULL; /* still the caller's */
		em_sampler_free(s);
		return EM_ERR_NOMEM;
	}
	img->px = NULL;
	img->width = img->height = 0;
	*out = s;
	return EM_OK;
}

void em_sampler_free(struct em_sampler *s)
{
	if (!s)
		return;
	for (int f = 0; f < 6; f++)
		for (int k = 1; k < MAX_LEVELS; k++)
			em_big_free(s->own[f][k], (size_t)s->pl[f][k].w *
						  (size_t)s->pl[f][k].h * 4 * sizeof(float));
	em_image_release(&s->img);
	free(s);
}

const struct em_layout_geom *em_sampler_geom(const struct em_sampler *s)
{
	return &s->g;
}

const struct em_image *em_sampler_image(const struct em_sampler *s)
{
	return &s->img;
}

