/* bench_quality.c: issue 9's image-quality measure on scenes/lit-room.obj
 * (bench/bake_cycles.sh), for latlong maps baked from the suggested probe.
 *
 *   bench_quality flip IN.exr OUT.exr   mirror the columns: Blender's
 *       equirect -> envmap's latlong (../shared/tools/cycles_render.py)
 *   bench_quality compare REF.exr TEST.exr
 *       MSE of TEST against REF, solid-angle weighted, mean of R G B, in
 *       three disjoint regions of texels, from the room's geometry (the
 *       constants below are tools/make_scenes.py's lit_room()):
 *         emitter  all of 4 x 4 points over the texel's footprint see the
 *                  emitter: left out of the others, as neither renderer
 *                  has noise to show there (Ke exactly but for slivers of
 *                  edge; their MSE is printed: ~1e-3 on values of 20)
 *         ceiling  the near field of the light, where area sampling's
 *                  1/d^2 is noisy: texels partly on the emitter (their
 *                  rest is the ceiling right beside it, or behind it 2 cm
 *                  above) and those whose centre ray hits the ceiling
 *                  within 1 m of the emitter's centre
 *         other    every other texel
 *       and "all" = ceiling + other.  Also the means (all texels, emitter
 *       included) and the orientation checks: TEST against REF as it is
 *       and mirrored, the mean colour of the +X (red) wall and of the
 *       emitter in both.
 * numpy is not on a fresh Debian machine: hence C, on the engine's EXR io. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "envmap/io.h"
#include "envmap/layout.h"
#include "envmap/vec.h"

static const double PROBE[3] = { -0.5, 1.4, 0.6 };
static const double ROOM_LO[3] = { -2, 0, -2 }, ROOM_HI[3] = { 2, 3, 2 };
static const double LIGHT[3] = { 0.6, 2.98, -0.4 }, LIGHT_HALF = 0.25;
static const double NEAR_RADIUS = 1.0;

enum region { R_EMITTER, R_CEILING, R_OTHER, R_RED_WALL, R_COUNT };

static int load(const char *path, struct em_image *img)
{
	struct em_read_opts ro;
	struct em_image_meta meta;
	em_read_opts_init(&ro);
	enum em_err e = em_io_load(path, &ro, img, &meta, NULL);
	if (e != EM_OK || img->width != 2 * img->height) {
		fprintf(stderr, "bench_quality: '%s': %s\n", path,
			e != EM_OK ? em_err_str(e) : "not a 2:1 latlong");
		return 1;
	}
	return 0;
}

static bool sees_emitter(struct em_vec3 d)
{
	double t = (LIGHT[1] - PROBE[1]) / d.y;
	if (!(t > 0))
		return false;
	return fabs(PROBE[0] + t * d.x - LIGHT[0]) <= LIGHT_HALF &&
	       fabs(PROBE[2] + t * d.z - LIGHT[2]) <= LIGHT_HALF;
}

/* Which wall the ray leaves the (convex) room through: 2 * axis + (1 at
 * the + end), and where. */
static int exit_wall(struct em_vec3 d, double hit[3])
{
	const double dir[3] = { d.x, d.y, d.z };
	double best = INFINITY;
	int wall = 0;
	for (int a = 0; a < 3; a++) {
		if (dir[a] == 0)
			continue;
		double t = ((dir[a] > 0 ? ROOM_HI[a] : ROOM_LO[a]) - PROBE[a]) / dir[a];
		if (t < best) {
			best = t;
			wall = 2 * a + (dir[a] > 0);
		}
	}
	for (int a = 0; a < 3; a++)
		hit[a] = PROBE[a] + best * dir[a];
	return wall;
}

static enum region classify(const struct em_layout_geom *g, int col, int row)
{
	struct em_vec3 d;
	int seen = 0;
	for (int i = 0; i < 16; i++)
		seen += em_layout_pos_to_dir(g, col + (i % 4 + 0.5) / 4, row + (i / 4 + 0.5) / 4, &d) &&
			sees_emitter(d);
	if (seen == 16)
		return R_EMITTER;
	if (seen > 0)
		return R_CEILING;
	double hit[3];
	em_layout_texel_to_dir(g, col, row, &d);
	int wall = exit_wall(d, hit);
	if (wall == 3 && hypot(hit[0] - LIGHT[0], hit[2] - LIGHT[2]) <= NEAR_RADIUS)
		return R_CEILING;
	return wall == 1 ? R_RED_WALL : R_OTHER;
}

struct sums {
	double w[R_COUNT], se[R_COUNT], se_mirror[R_COUNT];
	double mean_ref[3], mean_test[3], wall;
	double col_ref[R_COUNT][3], col_test[R_COUNT][3];
};

static double sq_err(const float *a, const float *b)
{
	double s = 0;
	for (int c = 0; c < 3; c++) {
		double e = (double)a[c] - (double)b[c];
		s += e * e;
	}
	return s / 3;
}

static void accumulate(const struct em_image *ref, const struct em_image *test, struct sums *s)
{
	struct em_layout_geom g;
	em_layout_geom_init(&g, EM_LAYOUT_LATLONG, ref->height);
	memset(s, 0, sizeof *s);
	for (int row = 0; row < ref->height; row++)
		for (int col = 0; col < ref->width; col++) {
			double w = em_layout_texel_solid_angle(&g, col + 0.5, row + 0.5);
			enum region r = classify(&g, col, row);
			const float *a = em_image_at(ref, col, row), *b = em_image_at(test, col, row);
			const float *m = em_image_at(ref, ref->width - 1 - col, row);
			s->w[r] += w;
			s->se[r] += w * sq_err(a, b);
			s->se_mirror[r] += w * sq_err(m, b);
			s->wall += w;
			for (int c = 0; c < 3; c++) {
				s->mean_ref[c] += w * (double)a[c];
				s->mean_test[c] += w * (double)b[c];
				s->col_ref[r][c] += w * (double)a[c];
				s->col_test[r][c] += w * (double)b[c];
			}
		}
}

static double avg3(const double v[3], double w)
{
	return (v[0] + v[1] + v[2]) / 3 / w;
}

static int compare(const char *ref_path, const char *test_path)
{
	struct em_image ref, test;
	if (load(ref_path, &ref) || load(test_path, &test))
		return 1;
	if (ref.width != test.width || ref.height != test.height) {
		fprintf(stderr, "bench_quality: %dx%d against %dx%d\n", ref.width, ref.height,
			test.width, test.height);
		return 1;
	}
	struct sums *s = malloc(sizeof *s);
	accumulate(&ref, &test, s);
	/* the red wall is part of "other" for the MSE */
	double w_other = s->w[R_OTHER] + s->w[R_RED_WALL];
	double se_other = s->se[R_OTHER] + s->se[R_RED_WALL];
	double w_all = s->w[R_CEILING] + w_other;
	double se_all = s->se[R_CEILING] + se_other;
	double mirror_all = s->se_mirror[R_CEILING] + s->se_mirror[R_OTHER] + s->se_mirror[R_RED_WALL];
	printf("mse all %.6e ceiling %.6e other %.6e emitter %.6e\n", se_all / w_all,
	       s->se[R_CEILING] / s->w[R_CEILING], se_other / w_other,
	       s->se[R_EMITTER] / s->w[R_EMITTER]);
	printf("solid angle sr: all %.4f ceiling %.4f other %.4f emitter %.4f\n", w_all,
	       s->w[R_CEILING], w_other, s->w[R_EMITTER]);
	double mr = avg3(s->mean_ref, s->wall), mt = avg3(s->mean_test, s->wall);
	printf("mean ref %.6f test %.6f ratio %.5f\n", mr, mt, mt / mr);
	printf("orientation: mse %.6e as is, %.6e mirrored; red wall RGB ref %.3f %.3f %.3f "
	       "test %.3f %.3f %.3f; emitter ref %.3f test %.3f\n",
	       se_all / w_all, mirror_all / w_all,
	       s->col_ref[R_RED_WALL][0] / s->w[R_RED_WALL], s->col_ref[R_RED_WALL][1] / s->w[R_RED_WALL],
	       s->col_ref[R_RED_WALL][2] / s->w[R_RED_WALL], s->col_test[R_RED_WALL][0] / s->w[R_RED_WALL],
	       s->col_test[R_RED_WALL][1] / s->w[R_RED_WALL], s->col_test[R_RED_WALL][2] / s->w[R_RED_WALL],
	       avg3(s->col_ref[R_EMITTER], s->w[R_EMITTER]), avg3(s->col_test[R_EMITTER], s->w[R_EMITTER]));
	free(s);
	em_image_release(&ref);
	em_image_release(&test);
	return 0;
}

static int flip(const char *in, const char *out)
{
	struct em_image img;
	if (load(in, &img))
		return 1;
	for (int row = 0; row < img.height; row++)
		for (int col = 0; col < img.width / 2; col++) {
			float *a = em_image_at(&img, col, row), *b = em_image_at(&img, img.width - 1 - col, row);
			for (int c = 0; c < 4; c++) {
				float t = a[c];
				a[c] = b[c];
				b[c] = t;
			}
		}
	struct em_write_opts wo;
	em_write_opts_init(&wo);
	wo.exr_float = true;
	wo.layout = "latlong";
	enum em_err e = em_io_save(out, EM_FORMAT_EXR, &img, &wo, NULL, NULL);
	em_image_release(&img);
	if (e != EM_OK) {
		fprintf(stderr, "bench_quality: '%s': %s\n", out, em_err_str(e));
		return 1;
	}
	return 0;
}

int main(int argc, char **argv)
{
	if (argc == 4 && strcmp(argv[1], "flip") == 0)
		return flip(argv[2], argv[3]);
	if (argc == 4 && strcmp(argv[1], "compare") == 0)
		return compare(argv[2], argv[3]);
	fprintf(stderr, "usage: bench_quality flip IN.exr OUT.exr\n"
			"       bench_quality compare REF.exr TEST.exr\n");
	return 2;
}
