/* resample.h: the engine's one loop. A target layout enumerates its
 * texels and their directions; a source answers radiance for batches of
 * directions with footprints; the result is an image of the target. */
#ifndef ENVMAP_RESAMPLE_H
#define ENVMAP_RESAMPLE_H

#include "envmap/err.h"
#include "envmap/image.h"
#include "envmap/layout.h"
#include "envmap/sample.h"
#include "envmap/vec.h"


struct em_source {
	/* rgba[4 i] for unit directions dirs[i], each standing for a solid
	 * angle fp[i] (sr); alpha is coverage. When res is not NULL, res[i]
	 * gets the solid angle of the source's own texels towards dirs[i]
	 * (0 for a source without a resolution: a scene, a pattern). Called
	 * concurrently from several threads: must not modify shared state,
	 * save one kind: counters for statistics (rays traced), atomics that
	 * ctx points to, which never change a result. */
	void (*radiance)(const void *ctx, int n, const struct em_vec3 *dirs,
			 const float *fp, float *rgba, float *res);
	const void *ctx;
};

/* An image through a sampler and filter; ctx must outlive the source. */
struct em_image_source {
	const struct em_sampler *sampler;
	enum em_filter filter;
};
void em_source_image(struct em_source *src, struct em_image_source *ctx,
		     const struct em_sampler *s, enum em_filter f);

struct em_resample_opts {
	/* area: each target texel is integrated over its footprint with
	 * k x k stratified sub-samples, k from the ratio of target to source
	 * texel solid angle (at most max_sub), each filtered by the source
	 * over its share of the footprint. Others: one sample per texel. */
	enum em_filter filter;
	int max_sub;
	double m[3][3]; /* target direction -> source direction (rotation,
			 * mirror); identity by default */
	float scale;    /* radiance factor (exposure), 1 by default */
};

void em_resample_opts_init(struct em_resample_opts *o);

/* Fills out (allocated here, g->width x g->height; released by the caller
 * with em_image_release) from src. Texels without a direction are 0 with
 * alpha 0; every other texel has alpha 1. The result does not depend on
 * the number of threads. EM_ERR_NOMEM. */
enum em_err em_resample(const struct em_source *src,
			const struct em_layout_geom *g,
			const struct em_resample_opts *o, struct em_image *out);

/* Rows y0 .. y0 + n - 1 of the target into buf (n * width RGBA floats,
 * rows contiguous), as em_resample would fill them: for writers that pull
 * rows, so the whole target never needs to be in memory. EM_ERR_NOMEM. */
enum em_err em_resample_rows(const struct em_source *src,
			     const struct em_layout_geom *g,
			     const struct em_resample_opts *o, int y0, int n,
			     float *buf);

/* A read-ahead row producer over em_resample_rows: while the caller
 * consumes band k (a writer compressing it), a thread of its own
 * resamples band k + 1, so resampling overlaps encoding. Rows y0 of the
 * stream are target rows y_offset + y0; `height` rows in all. */
struct em_resample_stream;

enum em_err em_resample_stream_open(struct em_resample_stream **out,
				    const struct em_source *src,
				    const struct em_layout_geom *g,
				    const struct em_resample_opts *o,
				    int y_offset, int height);
/* The same read-ahead over another producer of a width-wide target's
 * rows: fn(ctx, y, n, buf) fills rows y .. y + n - 1 (y_offset added)
 * into buf, on the stream's own thread (one call at a time), with an
 * OpenMP team of `threads` there (0: the caller's team size; one fewer
 * leaves the writer a core of its own). */
typedef enum em_err (*em_rows_fn)(void *ctx, int y0, int n, float *buf);
enum em_err em_rows_stream_open(struct em_resample_stream **out, em_rows_fn fn,
				void *ctx, int width, int y_offset, int height, int threads);
/* An em_rows getter (ctx = the stream): the returned rows stay valid
 * until the next call. */
const float *em_resample_stream_get(void *stream, int y0, int n, float *scratch,
				    enum em_err *err);
/* Seconds spent resampling so far (in either thread). */
double em_resample_stream_seconds(const struct em_resample_stream *s);
/* Waits for the worker and frees everything; NULL-safe. */
void em_resample_stream_close(struct em_resample_stream *s);

/* Matrix that rotates the environment by yaw about +Y, then pitch about
 * +X, then roll about +Z (degrees, right-handed), as the m of the options:
 * m = R^T, so that target(d) = source(R^T d). */
void em_rotation(double yaw, double pitch, double roll, double m[3][3]);
/* m := m * diag(mirror on axis 0, 1 or 2): mirrors the environment. */
void em_mirror(double m[3][3], int axis);

#endif
