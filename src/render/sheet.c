/* sheet.c: contact sheets (sheet.h). The one file that touches
 * stb_easy_font: its quads sit on an integer grid of font units, so a
 * line of text is a set of inked unit cells, and a texel's coverage is
 * the exact area of those cells (scaled) that fall inside it. */
#include <limits.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_easy_font.h>

#include "envmap/sheet.h"

/* The glyphs' ink spans font rows 0 (cap top) to 9 (descender bottom) of
 * stb_easy_font's 12-row line: those 9 rows are scaled to the height. */
#define GLYPH_ROWS 9
/* Quads per glyph: 11 at most in the font; a buffer for more. */
#define GLYPH_QUADS 16

void em_sheet_opts_init(struct em_sheet_opts *o)
{
	o->pad = 8;
	o->text_px = 13;
	for (int k = 0; k < 3; k++) {
		o->bg[k] = 0.18f;
		o->fg[k] = 0.9f;
	}
}

/* Printable ASCII as is, '?' for the rest (the font's table has 95
 * glyphs: indexing it with anything else reads out of bounds). */
static char glyph_char(char ch)
{
	return ch >= 32 && ch <= 126 ? ch : '?';
}

/* A UTF-8 continuation byte: part of the character before it, which
 * shows as one '?' (a file name's accented letter). */
static bool continues(char ch)
{
	return ((unsigned char)ch & 0xC0u) == 0x80u;
}

/* Width of text in font units. */
static int64_t text_units(const char *text)
{
	int64_t u = 0;
	for (const char *p = text; *p; p++) {
		char s[2] = { glyph_char(*p), 0 };
		if (!continues(*p))
			u += stb_easy_font_width(s);
	}
	return u;
}

int em_sheet_text_width(int px, const char *text)
{
	if (px < 1 || !text)
		return 0;
	int64_t w = (text_units(text) * px + GLYPH_ROWS - 1) / GLYPH_ROWS;
	return w > INT_MAX ? INT_MAX : (int)w;
}

/* The text's inked unit cells, cell[v * w + u] for row v < GLYPH_ROWS;
 * NULL when the allocation fails or the text is empty. */
static unsigned char *text_cells(const char *text, int64_t w)
{
	if (w < 1 || w > (int64_t)(SIZE_MAX / GLYPH_ROWS))
		return NULL;
	unsigned char *cell = calloc((size_t)w * GLYPH_ROWS, 1);
	if (!cell)
		return NULL;
	int64_t x = 0;
	for (const char *p = text; *p; p++) {
		char s[2] = { glyph_char(*p), 0 };
		if (continues(*p))
			continue;
		float vb[GLYPH_QUADS * 16]; /* 4 vertices of 16 bytes a quad */
		int q = stb_easy_font_print(0.0f, 0.0f, s, NULL, vb, sizeof vb);
		for (int i = 0; i < q; i++) {
			/* vertices 0 and 2 are opposite corners */
			const float *a = vb + 16 * i, *b = a + 8;
			int u0 = (int)a[0], v0 = (int)a[1];
			int u1 = (int)b[0], v1 = (int)b[1];
			for (int v = v0; v < v1 && v < GLYPH_ROWS; v++)
				for (int u = u0; u < u1; u++)
					if (x + u < w)
						cell[(size_t)v * (size_t)w +
						     (size_t)(x + u)] = 1;
		}
		x += stb_easy_font_width(s);
	}
	return cell;
}

/* The part of [a0, a1) that lies in [b0, b1). */
static double overlap(double a0, double a1, double b0, double b1)
{
	double lo = a0 > b0 ? a0 : b0, hi = a1 < b1 ? a1 : b1;
	return hi > lo ? hi - lo : 0.0;
}

/* A half-open rectangle of texels. */
struct box {
	int64_t x0, y0, x1, y1;
};

static void box_clip(struct box *b, const struct box *by)
{
	if (b->x0 < by->x0)
		b->x0 = by->x0;
	if (b->y0 < by->y0)
		b->y0 = by->y0;
	if (b->x1 > by->x1)
		b->x1 = by->x1;
	if (b->y1 > by->y1)
		b->y1 = by->y1;
}

/* em_sheet_text clipped to clip (within the image). */
static void draw_text(struct em_image *img, int64_t x, int64_t y, int px,
		      const float c[3], const char *text, const struct box *clip)
{
	if (!img || !img->px || px < 1 || !text || !c)
		return;
	int64_t w = text_units(text);
	double s = (double)px / GLYPH_ROWS; /* pixels per font unit */
	struct box b = { x, y, x + em_sheet_text_width(px, text), y + px };
	struct box im = { 0, 0, img->width, img->height };
	box_clip(&b, clip);
	box_clip(&b, &im);
	if (b.x0 >= b.x1 || b.y0 >= b.y1)
		return;
	unsigned char *cell = text_cells(text, w);
	if (!cell)
		return;
	for (int64_t j = b.y0; j < b.y1; j++) {
		/* the texel's rows, in font units from the text's top */
		double ty0 = (double)(j - y) / s, ty1 = (double)(j + 1 - y) / s;
		int v0 = (int)ty0, v1 = (int)ty1;
		if (v1 > GLYPH_ROWS - 1)
			v1 = GLYPH_ROWS - 1;
		for (int64_t i = b.x0; i < b.x1; i++) {
			double tx0 = (double)(i - x) / s, tx1 = (double)(i + 1 - x) / s;
			int64_t u0 = (int64_t)tx0, u1 = (int64_t)tx1;
			if (u1 > w - 1)
				u1 = w - 1;
			double cov = 0.0;
			for (int v = v0; v <= v1; v++) {
				double oy = overlap(v, v + 1, ty0, ty1);
				for (int64_t u = u0; u <= u1; u++)
					if (cell[(size_t)v * (size_t)w + (size_t)u])
						cov += oy * overlap((double)u, (double)(u + 1),
								    tx0, tx1);
			}
			/* areas in font units squared; a texel is 1 / s^2 of them */
			float k = (float)(cov * s * s > 1.0 ? 1.0 : cov * s * s);
			if (k <= 0.0f)
				continue;
			float *t = em_image_at(img, (int)i, (int)j);
			for (int ch = 0; ch < 3; ch++)
				t[ch] += (c[ch] - t[ch]) * k;
			t[3] += (1.0f - t[3]) * k;
		}
	}
	free(cell);
}

void em_sheet_text(struct em_image *img, int x, int y, int px, const float c[3],
		   const char *text)
{
	struct box all = { INT64_MIN, INT64_MIN, INT64_MAX, INT64_MAX };
	draw_text(img, x, y, px, c, text, &all);
}

/* ---- the sheet ---- */

/* The tile's image when it has texels, else NULL (an empty cell). */
static const struct em_image *tile_image(const struct em_sheet_tile *t)
{
	const struct em_image *im = t->img;
	return im && im->px && im->width > 0 && im->height > 0 ? im : NULL;
}

struct layout {
	int *colx, *colw; /* per column */
	int *rowy, *rowh; /* per row: the tiles' top, the highest tile */
	int line, width, height;
};

static void layout_release(struct layout *l)
{
	free(l->colx);
	free(l->colw);
	free(l->rowy);
	free(l->rowh);
	memset(l, 0, sizeof *l);
}

/* Adds step to *acc, false once the sum is past the largest side. */
static bool grow(int64_t *acc, int64_t step)
{
	*acc += step;
	return *acc <= EM_IMAGE_MAX_DIM;
}

static enum em_err layout_init(struct layout *l, const struct em_sheet_tile *tiles,
			       int rows, int cols, const char *const *row_labels,
			       const struct em_sheet_opts *o)
{
	memset(l, 0, sizeof *l);
	l->colx = calloc((size_t)cols, sizeof *l->colx);
	l->colw = calloc((size_t)cols, sizeof *l->colw);
	l->rowy = calloc((size_t)rows, sizeof *l->rowy);
	l->rowh = calloc((size_t)rows, sizeof *l->rowh);
	if (!l->colx || !l->colw || !l->rowy || !l->rowh) {
		layout_release(l);
		return EM_ERR_NOMEM;
	}
	for (int r = 0; r < rows; r++)
		for (int c = 0; c < cols; c++) {
			const struct em_image *im =
				tile_image(&tiles[(size_t)r * (size_t)cols + (size_t)c]);
			if (!im)
				continue;
			if (im->width > EM_IMAGE_MAX_DIM || im->height > EM_IMAGE_MAX_DIM) {
				layout_release(l);
				return EM_ERR_RANGE;
			}
			if (im->width > l->colw[c])
				l->colw[c] = im->width;
			if (im->height > l->rowh[r])
				l->rowh[r] = im->height;
		}
	/* o->pad and text_px are at most the largest side here */
	l->line = o->text_px > 0 ? o->text_px + o->pad / 2 : 0;
	int64_t w = o->pad, h = o->pad;
	bool ok = true;
	for (int c = 0; c < cols && ok; c++) {
		l->colx[c] = (int)w;
		ok = grow(&w, (int64_t)l->colw[c] + o->pad);
	}
	for (int r = 0; r < rows && ok; r++) {
		if (row_labels && row_labels[r])
			ok = grow(&h, l->line);
		l->rowy[r] = (int)h;
		ok = ok && grow(&h, (int64_t)l->rowh[r] + l->line + o->pad);
	}
	if (!ok || em_image_check_size(w, h, EM_IMAGE_DEFAULT_CAP) != EM_OK) {
		layout_release(l);
		return EM_ERR_RANGE;
	}
	l->width = (int)w;
	l->height = (int)h;
	return EM_OK;
}

/* Composites premultiplied im over the opaque sheet at x, y. */
static void draw_tile(struct em_image *out, const struct em_image *im, int x, int y)
{
	for (int j = 0; j < im->height; j++) {
		const float *s = em_image_at(im, 0, j);
		float *d = em_image_at(out, x, y + j);
		for (int i = 0; i < im->width; i++, s += 4, d += 4) {
			float k = 1.0f - s[3];
			for (int ch = 0; ch < 3; ch++)
				d[ch] = s[ch] + d[ch] * k;
		}
	}
}

enum em_err em_sheet_compose(const struct em_sheet_tile *tiles, int rows, int cols,
			     const char *const *row_labels,
			     const struct em_sheet_opts *o, struct em_image *out)
{
	struct em_sheet_opts def;
	if (!o) {
		em_sheet_opts_init(&def);
		o = &def;
	}
	out->width = out->height = 0;
	out->px = NULL;
	if (!tiles || rows < 1 || cols < 1 || o->pad < 0 || o->text_px < 0 ||
	    o->pad > EM_IMAGE_MAX_DIM || o->text_px > EM_IMAGE_MAX_DIM)
		return EM_ERR_RANGE;
	struct layout l;
	enum em_err e = layout_init(&l, tiles, rows, cols, row_labels, o);
	if (e != EM_OK)
		return e;
	e = em_image_init(out, l.width, l.height, EM_IMAGE_DEFAULT_CAP);
	if (e != EM_OK) {
		layout_release(&l);
		return e;
	}
	size_t n = (size_t)l.width * (size_t)l.height;
	for (size_t i = 0; i < n; i++) {
		memcpy(out->px + 4 * i, o->bg, sizeof o->bg);
		out->px[4 * i + 3] = 1.0f;
	}
	int half = o->pad / 2;
	for (int r = 0; r < rows; r++) {
		if (row_labels && row_labels[r]) {
			struct box clip = { o->pad, l.rowy[r] - l.line,
					    l.width - o->pad, l.rowy[r] - l.line + o->text_px };
			draw_text(out, clip.x0, clip.y0, o->text_px, o->fg,
				  row_labels[r], &clip);
		}
		for (int c = 0; c < cols; c++) {
			const struct em_sheet_tile *t =
				&tiles[(size_t)r * (size_t)cols + (size_t)c];
			const struct em_image *im = tile_image(t);
			if (im)
				draw_tile(out, im, l.colx[c] + (l.colw[c] - im->width) / 2,
					  l.rowy[r] + (l.rowh[r] - im->height) / 2);
			if (!t->label || o->text_px < 1)
				continue;
			int tw = em_sheet_text_width(o->text_px, t->label);
			int y = l.rowy[r] + l.rowh[r] + half;
			struct box clip = { l.colx[c], y, (int64_t)l.colx[c] + l.colw[c],
					    (int64_t)y + o->text_px };
			int64_t x = tw < l.colw[c] ? l.colx[c] + (l.colw[c] - tw) / 2
						   : l.colx[c];
			draw_text(out, x, y, o->text_px, o->fg, t->label, &clip);
		}
	}
	layout_release(&l);
	return EM_OK;
}
