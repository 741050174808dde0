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
 * copied, not owned; alpha composites them over the background. out is
 * allocated here (em_image_release). EM_ERR_RANGE (no cells, a sheet
 * over 2^28 texels), EM_ERR_NOMEM. */
enum em_err em_sheet_compose(const struct em_sheet_tile *tiles, int rows, int cols,
			     const char *const *row_labels,
			     const struct em_sheet_opts *o, struct em_image *out);

/* Draws text (ASCII; others as '?') with its top-left corner at x, y and
 * a height of px pixels in colour c into img, clipped to the image. */
void em_sheet_text(struct em_image *img, int x, int y, int px, const float c[3],
		   const char *text);

#endif
