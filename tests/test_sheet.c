/* test_sheet.c: contact sheets: every texel of a laid-out sheet against
 * the layout worked by hand, compositing against its formula, text as
 * the exact area of glyphs whose shapes are known ('-' is one bar), and
 * clipping against the same text drawn unclipped and cropped. */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "envmap/sheet.h"

/* An opaque w x h tile whose texels say where they came from. */
static struct em_image tile(int id, int w, int h)
{
	struct em_image im;
	assert_int_equal(em_image_init(&im, w, h, 0), EM_OK);
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++) {
			float *t = em_image_at(&im, x, y);
			t[0] = (float)id / 8.0f;
			t[1] = (float)x / 64.0f;
			t[2] = (float)y / 64.0f;
			t[3] = 1.0f;
		}
	return im;
}

static void opts(struct em_sheet_opts *o, int pad, int text_px)
{
	em_sheet_opts_init(o);
	o->pad = pad;
	o->text_px = text_px;
	o->bg[0] = 0.5f;
	o->bg[1] = 0.25f;
	o->bg[2] = 0.125f;
	o->fg[0] = o->fg[1] = o->fg[2] = 1.0f;
}

static bool is_bg(const float *t, const struct em_sheet_opts *o)
{
	return t[0] == o->bg[0] && t[1] == o->bg[1] && t[2] == o->bg[2] &&
	       t[3] == 1.0f;
}

/* Texels of a's w x h tile at x0, y0 in the sheet equal the tile's. */
static void assert_tile_at(const struct em_image *s, const struct em_image *a,
			   int x0, int y0)
{
	for (int y = 0; y < a->height; y++)
		for (int x = 0; x < a->width; x++)
			assert_memory_equal(em_image_at(s, x0 + x, y0 + y),
					    em_image_at(a, x, y), 4 * sizeof(float));
}

struct rect {
	int x, y, w, h;
};

static bool in_rects(const struct rect *r, int n, int x, int y)
{
	for (int i = 0; i < n; i++)
		if (x >= r[i].x && x < r[i].x + r[i].w && y >= r[i].y && y < r[i].y + r[i].h)
			return true;
	return false;
}

static void sheet_opts_init__defaults_as_documented(void **state)
{
	(void)state;
	struct em_sheet_opts o;
	em_sheet_opts_init(&o);
	assert_int_equal(o.pad, 8);
	assert_int_equal(o.text_px, 13);
	for (int k = 0; k < 3; k++) {
		assert_near(o.bg[k], 0.18, 1e-7);
		assert_near(o.fg[k], 0.9, 1e-7);
	}
}

/* 2 x 3 cells, pad 3, no text: colw 5, 6, 1; rowh 7, 3; columns at 3,
 * 11, 20; rows at 3, 13; 24 x 19. Every texel is a tile's or bg. */
static void sheet_compose__layout_by_hand__every_texel(void **state)
{
	(void)state;
	struct em_image a = tile(1, 5, 4), b = tile(2, 2, 7), c = tile(3, 3, 2),
			d = tile(4, 6, 3), e = tile(5, 1, 1);
	struct em_sheet_tile t[6] = { { &a, NULL }, { &b, NULL }, { NULL, NULL },
				      { &c, NULL }, { &d, NULL }, { &e, NULL } };
	struct em_sheet_opts o;
	opts(&o, 3, 0);
	struct em_image s;
	assert_int_equal(em_sheet_compose(t, 2, 3, NULL, &o, &s), EM_OK);
	assert_int_equal(s.width, 24);
	assert_int_equal(s.height, 19);
	/* centred, offsets rounded down */
	const struct rect at[5] = { { 3, 4, 5, 4 }, { 13, 3, 2, 7 }, { 4, 13, 3, 2 },
				    { 11, 13, 6, 3 }, { 20, 14, 1, 1 } };
	const struct em_image *im[5] = { &a, &b, &c, &d, &e };
	for (int i = 0; i < 5; i++)
		assert_tile_at(&s, im[i], at[i].x, at[i].y);
	assert_true(is_bg(em_image_at(&s, 20, 3), &o)); /* the empty cell */
	for (int y = 0; y < s.height; y++)
		for (int x = 0; x < s.width; x++)
			if (!in_rects(at, 5, x, y))
				assert_true(is_bg(em_image_at(&s, x, y), &o));
	em_image_release(&s);
	struct em_image *own[5] = { &a, &b, &c, &d, &e };
	for (int i = 0; i < 5; i++)
		em_image_release(own[i]);
}

/* pad 4, text 9 (a font unit a texel, so glyph bars are exact): line
 * 9 + 4 / 2 = 11. Row 1 has a title. colw 5, 7; rowh 5, 5; columns at 4,
 * 13; width 4 + 9 + 11 = 24; row 0's tiles at y 4, its labels at 4 + 5 +
 * 2 = 11; row 1's title at 24, tiles at 35, labels at 42; height 55.
 * '|' is the unit bar x 0..1, y 0..7 in a 3-unit advance; '-' the bar
 * x 0..4, y 3..4 in 6. */
static void sheet_compose__labels_and_titles__in_their_boxes(void **state)
{
	(void)state;
	struct em_image a = tile(1, 5, 5), b = tile(2, 7, 3);
	struct em_sheet_tile t[4] = { { &a, "|" }, { &b, "WWWWWWWWWW" },
				      { NULL, "-" }, { &a, "|" } };
	const char *titles[2] = { NULL, "-" };
	struct em_sheet_opts o;
	opts(&o, 4, 9);
	struct em_image s;
	assert_int_equal(em_sheet_compose(t, 2, 2, titles, &o, &s), EM_OK);
	assert_int_equal(s.width, 24);
	assert_int_equal(s.height, 55);
	const struct rect tiles[3] = { { 4, 4, 5, 5 }, { 13, 5, 7, 3 }, { 14, 35, 5, 5 } };
	assert_tile_at(&s, &a, 4, 4);
	assert_tile_at(&s, &b, 13, 5);
	assert_tile_at(&s, &a, 14, 35);
	/* '|' centred in column 0 at 4 + (5 - 3) / 2; the title's '-' at
	 * x = pad; the empty cell's '-' (6 wide) left-aligned; '|' in
	 * column 1 at 13 + (7 - 3) / 2 */
	const struct rect ink[4] = { { 5, 11, 1, 7 }, { 4, 27, 4, 1 }, { 4, 45, 4, 1 },
				     { 15, 42, 1, 7 } };
	const struct rect wbox = { 13, 11, 7, 9 }; /* the clipped label's cell */
	int wink = 0;
	for (int y = 0; y < s.height; y++)
		for (int x = 0; x < s.width; x++) {
			const float *p = em_image_at(&s, x, y);
			if (in_rects(tiles, 3, x, y))
				continue;
			if (in_rects(ink, 4, x, y)) {
				assert_true(p[0] == 1.0f && p[1] == 1.0f && p[2] == 1.0f &&
					    p[3] == 1.0f);
			} else if (in_rects(&wbox, 1, x, y)) {
				wink += !is_bg(p, &o);
			} else {
				assert_true(is_bg(p, &o));
			}
		}
	/* the W's fill their box's width, then stop at its edge */
	assert_true(wink > 20);
	for (int y = 11; y < 20; y++)
		assert_true(is_bg(em_image_at(&s, 20, y), &o));
	em_image_release(&s);
	em_image_release(&a);
	em_image_release(&b);
}

/* Premultiplied tiles: rgb + bg (1 - alpha), and the sheet opaque. */
static void sheet_compose__alpha_over_background(void **state)
{
	(void)state;
	struct em_image a;
	assert_int_equal(em_image_init(&a, 3, 1, 0), EM_OK);
	const float px[12] = { 0.1f, 0.2f, 0.05f, 0.25f, 0, 0, 0, 0, 0.3f, 0.6f, 0.9f, 1 };
	memcpy(a.px, px, sizeof px);
	struct em_sheet_tile t = { &a, NULL };
	struct em_sheet_opts o;
	opts(&o, 1, 0);
	struct em_image s;
	assert_int_equal(em_sheet_compose(&t, 1, 1, NULL, &o, &s), EM_OK);
	assert_int_equal(s.width, 5);
	assert_int_equal(s.height, 3);
	const float *p = em_image_at(&s, 1, 1);
	assert_near(p[0], 0.1 + 0.5 * 0.75, 1e-6);
	assert_near(p[1], 0.2 + 0.25 * 0.75, 1e-6);
	assert_near(p[2], 0.05 + 0.125 * 0.75, 1e-6);
	assert_near(p[3], 1.0, 0);
	assert_true(is_bg(em_image_at(&s, 2, 1), &o)); /* transparent: bg */
	p = em_image_at(&s, 3, 1);                     /* opaque: the tile */
	assert_true(p[0] == 0.3f && p[1] == 0.6f && p[2] == 0.9f && p[3] == 1.0f);
	em_image_release(&s);
	em_image_release(&a);
}

/* The area of [x0, x1) x [y0, y1) inside texel (i, j). */
static double rect_cover(double x0, double x1, double y0, double y1, int i, int j)
{
	double w = fmin(x1, i + 1.0) - fmax(x0, i);
	double h = fmin(y1, j + 1.0) - fmax(y0, j);
	return w > 0 && h > 0 ? w * h : 0;
}

/* '-' (units x 0..4, y 3..4) at a scale of px / 9 texels a unit, as
 * the exact area in each texel: at 9 and 18 whole texels, at 12 (4/3)
 * partial ones on the right and bottom edges. Colour and alpha are
 * blended by that area; nothing outside the bar is touched. */
static void sheet_text__dash__exact_coverage(void **state)
{
	(void)state;
	const float c[3] = { 1.0f, 0.5f, 0.25f };
	const int sizes[3] = { 9, 18, 12 };
	for (int k = 0; k < 3; k++) {
		struct em_image im;
		assert_int_equal(em_image_init(&im, 20, 20, 0), EM_OK);
		em_sheet_text(&im, 2, 5, sizes[k], c, "-");
		double sc = sizes[k] / 9.0, sum = 0;
		for (int j = 0; j < 20; j++)
			for (int i = 0; i < 20; i++) {
				double want = rect_cover(2, 2 + 4 * sc, 5 + 3 * sc, 5 + 4 * sc, i, j);
				const float *p = em_image_at(&im, i, j);
				assert_near(p[3], want, 1e-6);
				assert_near(p[0], want * (double)c[0], 1e-6);
				assert_near(p[1], want * (double)c[1], 1e-6);
				assert_near(p[2], want * (double)c[2], 1e-6);
				sum += (double)p[3];
			}
		assert_near(sum, 4 * sc * sc, 1e-5);
		assert_int_equal(em_sheet_text_width(sizes[k], "-"),
				 (int)ceil(6 * sc - 1e-9));
		em_image_release(&im);
	}
}

static double alpha_sum(const struct em_image *im)
{
	double s = 0;
	for (int j = 0; j < im->height; j++)
		for (int i = 0; i < im->width; i++)
			s += (double)em_image_at(im, i, j)[3];
	return s;
}

/* Any text: at 9 texels high every texel is inked or not, at 13 the same
 * ink scaled by (13 / 9)^2 in area, all within y .. y + px and x .. x +
 * the width. */
static void sheet_text__any_text__area_scales_inside_its_box(void **state)
{
	(void)state;
	const float c[3] = { 1, 1, 1 };
	const char *text = "Envmap: 0.25 {ggx} gj_Q";
	double area9 = 0;
	for (int px = 9; px <= 13; px += 4) {
		struct em_image im;
		assert_int_equal(em_image_init(&im, 300, 40, 0), EM_OK);
		em_sheet_text(&im, 7, 11, px, c, text);
		int w = em_sheet_text_width(px, text);
		assert_true(w > 0 && 7 + w < 300);
		for (int j = 0; j < im.height; j++)
			for (int i = 0; i < im.width; i++) {
				float a = em_image_at(&im, i, j)[3];
				if (i < 7 || i >= 7 + w || j < 11 || j >= 11 + px)
					assert_true(a == 0.0f);
				if (px == 9)
					assert_true(a == 0.0f || a == 1.0f);
			}
		if (px == 9)
			area9 = alpha_sum(&im);
		else
			assert_near(alpha_sum(&im), area9 * 13 * 13 / 81, 1e-3);
		/* the ink reaches the top row and the bottom one ('g', '_') */
		double top = 0, bottom = 0;
		for (int i = 0; i < im.width; i++) {
			top += (double)em_image_at(&im, i, 11)[3];
			bottom += (double)em_image_at(&im, i, 11 + px - 1)[3];
		}
		assert_true(top > 0 && bottom > 0);
		em_image_release(&im);
	}
	assert_true(area9 > 100);
}

/* Clipped at every edge of a small image: the same texels as the text
 * drawn whole into a big one and cropped (and, under SANITIZE, no write
 * outside). A UTF-8 character or a byte outside printable ASCII is one
 * '?'. */
static void sheet_text__clipped__equals_cropped(void **state)
{
	(void)state;
	const float c[3] = { 0.9f, 0.8f, 0.7f };
	const int at[4][2] = { { -7, -3 }, { -40, 2 }, { 3, -20 }, { 2, 3 } };
	for (int k = 0; k < 4; k++) {
		struct em_image small, big;
		assert_int_equal(em_image_init(&small, 6, 5, 0), EM_OK);
		assert_int_equal(em_image_init(&big, 200, 100, 0), EM_OK);
		em_sheet_text(&small, at[k][0], at[k][1], 30, c, "W@M#");
		em_sheet_text(&big, 50 + at[k][0], 50 + at[k][1], 30, c, "W@M#");
		for (int j = 0; j < 5; j++)
			assert_memory_equal(em_image_at(&small, 0, j), em_image_at(&big, 50, 50 + j),
					    6 * 4 * sizeof(float));
		em_image_release(&small);
		em_image_release(&big);
	}
	struct em_image a, b;
	assert_int_equal(em_image_init(&a, 40, 12, 0), EM_OK);
	assert_int_equal(em_image_init(&b, 40, 12, 0), EM_OK);
	/* e-acute (2 bytes), a euro sign (3), newline, DEL, a stray
	 * continuation byte (part of the DEL's '?') */
	em_sheet_text(&a, 1, 1, 9, c, "\xc3\xa9\xe2\x82\xac\n\x7f\x80");
	em_sheet_text(&b, 1, 1, 9, c, "????");
	assert_int_equal(em_sheet_text_width(9, "\xc3\xa9\xe2\x82\xac\n\x7f\x80"),
			 em_sheet_text_width(9, "????"));
	assert_memory_equal(a.px, b.px, 40 * 12 * 4 * sizeof(float));
	assert_true(alpha_sum(&a) > 0);
	/* nothing for a height below 1 or no text */
	em_image_release(&b);
	assert_int_equal(em_image_init(&b, 40, 12, 0), EM_OK);
	em_sheet_text(&b, 1, 1, 0, c, "?");
	em_sheet_text(&b, 1, 1, 9, c, NULL);
	assert_true(alpha_sum(&b) == 0);
	assert_int_equal(em_sheet_text_width(0, "?"), 0);
	em_image_release(&a);
	em_image_release(&b);
}

/* No cells, bad options, over 65536 a side or 2^28 texels: EM_ERR_RANGE
 * with out left empty and nothing allocated for the sheet. */
static void sheet_compose__size_caps(void **state)
{
	(void)state;
	struct em_image wide;
	assert_int_equal(em_image_init(&wide, 40000, 1, 0), EM_OK);
	struct em_sheet_tile two[2] = { { &wide, NULL }, { &wide, NULL } };
	struct em_sheet_opts o;
	opts(&o, 0, 0);
	struct em_image s;
	assert_int_equal(em_sheet_compose(two, 0, 1, NULL, &o, &s), EM_ERR_RANGE);
	assert_null(s.px);
	assert_int_equal(em_sheet_compose(two, 1, 0, NULL, &o, &s), EM_ERR_RANGE);
	assert_int_equal(em_sheet_compose(NULL, 1, 1, NULL, &o, &s), EM_ERR_RANGE);
	struct em_sheet_tile none = { NULL, "x" };
	/* one empty cell, no pad, no text: no texels */
	assert_int_equal(em_sheet_compose(&none, 1, 1, NULL, &o, &s), EM_ERR_RANGE);
	/* 2 x 40000 wide: 80000 > 65536 */
	assert_int_equal(em_sheet_compose(two, 1, 2, NULL, &o, &s), EM_ERR_RANGE);
	assert_null(s.px);
	assert_int_equal(s.width, 0);
	/* 40000 x 1 tiles in 7000 rows: 2.8e8 > 2^28 texels */
	int rows = 7000;
	struct em_sheet_tile *col = calloc((size_t)rows, sizeof *col);
	assert_non_null(col);
	for (int r = 0; r < rows; r++)
		col[r].img = &wide;
	assert_int_equal(em_sheet_compose(col, rows, 1, NULL, &o, &s), EM_ERR_RANGE);
	assert_null(s.px);
	/* one of them, pad 1: 40002 x 3 */
	o.pad = 1;
	assert_int_equal(em_sheet_compose(col, 1, 1, NULL, &o, &s), EM_OK);
	assert_int_equal(s.width, 40002);
	assert_int_equal(s.height, 3);
	em_image_release(&s);
	o.pad = -1;
	assert_int_equal(em_sheet_compose(&none, 1, 1, NULL, &o, &s), EM_ERR_RANGE);
	o.pad = 0;
	o.text_px = -1;
	assert_int_equal(em_sheet_compose(&none, 1, 1, NULL, &o, &s), EM_ERR_RANGE);
	/* defaults when o is NULL: pad 8, a label line 13 + 4 under the cell */
	assert_int_equal(em_sheet_compose(&none, 1, 1, NULL, NULL, &s), EM_OK);
	assert_int_equal(s.width, 16);
	assert_int_equal(s.height, 8 + 17 + 8);
	em_image_release(&s);
	free(col);
	/* 70000 rows of a 1 x 1 tile: 70000 texels, but over 65536 high */
	struct em_image dot;
	assert_int_equal(em_image_init(&dot, 1, 1, 0), EM_OK);
	rows = 70000;
	opts(&o, 0, 0);
	col = calloc((size_t)rows, sizeof *col);
	assert_non_null(col);
	for (int r = 0; r < rows; r++)
		col[r].img = &dot;
	assert_int_equal(em_sheet_compose(col, rows, 1, NULL, &o, &s), EM_ERR_RANGE);
	assert_int_equal(em_sheet_compose(col, 60000, 1, NULL, &o, &s), EM_OK);
	assert_int_equal(s.height, 60000);
	em_image_release(&s);
	free(col);
	em_image_release(&dot);
	em_image_release(&wide);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(sheet_opts_init__defaults_as_documented),
		cmocka_unit_test(sheet_compose__layout_by_hand__every_texel),
		cmocka_unit_test(sheet_compose__labels_and_titles__in_their_boxes),
		cmocka_unit_test(sheet_compose__alpha_over_background),
		cmocka_unit_test(sheet_text__dash__exact_coverage),
		cmocka_unit_test(sheet_text__any_text__area_scales_inside_its_box),
		cmocka_unit_test(sheet_text__clipped__equals_cropped),
		cmocka_unit_test(sheet_compose__size_caps),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
