/* sheet.h: contact sheets: tiles (rendered balls, a map's cross) laid
 * out in a grid with text labels, for a file browser or a web page.
 * Pixel values are display-referred (tone-mapped, linear 0..1): the
 * sheet is written to PNG with no further tone curve. */
#ifndef ENVMAP_SHEET_H
#define ENVMAP_SHEET_H

#include "envmap/err.h"
#include "envmap/image.h"

struct em_sheet_tile {
	const struct em_image *img; /* RGBA float, any size; NULL: an empty cell */
	const char *label;          /* under the tile; NULL: none */
};

struct em_sheet_opts {
	int pad;         /* pixels between and around cells: 8 */
	int text_px;     /* label height in pixels: 13 */
	float bg[3];     /* sheet background: 0.18 grey */
	float fg[3];     /* label colour: 0.9 */
};

void em_sheet_opts_init(struct em_sheet_opts *o);

/* A sheet of rows x cols cells, tiles[r * cols + c], each cell as wide as
 * its column's widest tile and as high as its row's highest tile plus a
 * label line; row_labels[r] (row_labels or any entry may be NULL), the
 * row's title (a map's file name), on a line above the row. Tiles are
 * copied, not owned; their RGBA is premultiplied (alpha the coverage, as
 * a renderer's averaged samples and sample.h's images are), so a texel
 * becomes rgb + bg (1 - alpha); the sheet is opaque. A tile with no
 * texels is an empty cell. o NULL: the defaults. out is allocated here
 * (em_image_release) and left empty on failure. EM_ERR_RANGE (no cells,
 * a negative pad or text_px, a tile over 65536 a side, a sheet over
 * 65536 a side or 2^28 texels), EM_ERR_NOMEM.
 *
 * The layout, in whole pixels (line = text_px + pad / 2 when text_px >
 * 0, else 0; title = line for a row with a title, else 0):
 *   column c's x = pad + sum over k < c of (colw[k] + pad)
 *   row r's tiles' y = pad + title[r] + sum over k < r of
 *                      (title[k] + rowh[k] + line + pad)
 *   width = pad + sum (colw + pad), height = pad + sum (title + rowh +
 *   line + pad)
 * A tile is centred in its cell (offsets (colw - w) / 2, (rowh - h) / 2,
 * rounded down); its label is centred under the cell pad / 2 below the
 * row's tiles (left-aligned when wider) and clipped to the cell's width
 * and text_px rows; a title starts at x = pad, y = the row's tiles' y -
 * line, clipped to x < width - pad. */
enum em_err em_sheet_compose(const struct em_sheet_tile *tiles, int rows, int cols,
			     const char *const *row_labels,
			     const struct em_sheet_opts *o, struct em_image *out);

/* Draws text (printable ASCII; a UTF-8 character or any other byte as
 * one '?') with its top-left corner at x, y and a height of px pixels in
 * colour c into img, clipped to the image: the font's ink, cap top to
 * descender bottom, fills rows y .. y + px - 1 and columns x .. x +
 * em_sheet_text_width - 1, each texel blended towards c by the exact
 * area the glyphs cover (alpha likewise towards 1). Nothing is drawn for
 * px < 1 or when a scratch allocation fails. */
void em_sheet_text(struct em_image *img, int x, int y, int px, const float c[3],
		   const char *text);

/* The width in pixels of text drawn px high (0 for px < 1 or NULL). */
int em_sheet_text_width(int px, const char *text);

#endif
