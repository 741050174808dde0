/* resample_stream.c: double-buffered read-ahead over em_resample_rows
 * (or any producer of rows: the bake's sample driver), so that making
 * band k + 1 overlaps the writer's work on band k. */
#include <omp.h>
#include <pthread.h>
#include <stdlib.h>

#include "envmap/clock.h"
#include "envmap/resample.h"

struct em_resample_stream {
	const struct em_source *src;
	const struct em_layout_geom *g;
	const struct em_resample_opts *o;
	em_rows_fn fn; /* or this producer, with ctx */
	void *ctx;
	int y_offset, height, width;
	int threads; /* the caller's OpenMP team size, for the worker too */
	float *buf[2];
	size_t cap_rows;
	int cur; /* buffer handed to the caller last */
	/* the job of the worker: rows [job_y0, job_y0 + job_n) into buf[!cur] */
	pthread_t thread;
	pthread_mutex_t mu;
	pthread_cond_t cv;
	bool started, has_job, job_done, quit;
	int job_y0, job_n;
	enum em_err job_err;
	double seconds;
};

static enum em_err run(struct em_resample_stream *s, int y0, int n, float *buf)
{
	double t0 = em_clock_now();
	enum em_err e = s->fn(s->ctx, s->y_offset + y0, n, buf);
	double dt = em_clock_now() - t0;
	pthread_mutex_lock(&s->mu);
	s->seconds += dt;
	pthread_mutex_unlock(&s->mu);
	return e;
}

static void *worker(void *arg)
{
	struct em_resample_stream *s = arg;
	/* a new thread starts with OpenMP's defaults, not the caller's
	 * --threads */
	omp_set_num_threads(s->threads);
	pthread_mutex_lock(&s->mu);
	for (;;) {
		while (!s->quit && (!s->has_job || s->job_done))
			pthread_cond_wait(&s->cv, &s->mu);
		if (s->quit)
			break;
		int y0 = s->job_y0, n = s->job_n;
		float *buf = s->buf[!s->cur];
		pthread_mutex_unlock(&s->mu);
		enum em_err e = run(s, y0, n, buf);
		pthread_mutex_lock(&s->mu);
		s->job_err = e;
		s->job_done = true;
		pthread_cond_broadcast(&s->cv);
	}
	pthread_mutex_unlock(&s->mu);
	return NULL;
}

/* threads: the worker's team size, 0 for the caller's */
static enum em_err open_stream(struct em_resample_stream **out,
			       struct em_resample_stream *s, int y_offset, int height,
			       int width, int threads)
{
	if (!s)
		return EM_ERR_NOMEM;
	s->y_offset = y_offset;
	s->height = height;
	s->width = width;
	s->threads = threads > 0 ? threads : omp_get_max_threads();
	pthread_mutex_init(&s->mu, NULL);
	pthread_cond_init(&s->cv, NULL);
	/* without a thread, the stream still works, synchronously */
	s->started = pthread_create(&s->thread, NULL, worker, s) == 0;
	*out = s;
	return EM_OK;
}

/* The resampler as the stream's row producer (ctx: the stream). */
static enum em_err resample_fn(void *ctx, int y0, int n, float *buf)
{
	const struct em_resample_stream *s = ctx;
	return em_resample_rows(s->src, s->g, s->o, y0, n, buf);
}

enum em_err em_resample_stream_open(struct em_resample_stream **out,
				    const struct em_source *src,
				    const struct em_layout_geom *g,
				    const struct em_resample_opts *o,
				    int y_offset, int height)
{
	struct em_resample_stream *s = calloc(1, sizeof *s);
	if (s) {
		s->src = src;
		s->g = g;
		s->o = o;
		s->fn = resample_fn;
		s->ctx = s;
	}
	return open_stream(out, s, y_offset, height, g->width, 0);
}

enum em_err em_rows_stream_open(struct em_resample_stream **out, em_rows_fn fn,
				void *ctx, int width, int y_offset, int height, int threads)
{
	struct em_resample_stream *s = calloc(1, sizeof *s);
	if (s) {
		s->fn = fn;
		s->ctx = ctx;
	}
	return open_stream(out, s, y_offset, height, width, threads);
}

/* Waits for the worker's job; true when it held rows [y0, y0 + n). */
static bool collect(struct em_resample_stream *s, int y0, int n, enum em_err *e)
{
	pthread_mutex_lock(&s->mu);
	while (s->has_job && !s->job_done)
		pthread_cond_wait(&s->cv, &s->mu);
	bool hit = s->has_job && s->job_y0 == y0 && s->job_n == n;
	*e = s->job_err;
	s->has_job = false;
	pthread_mutex_unlock(&s->mu);
	return hit;
}

static bool reserve(struct em_resample_stream *s, int n)
{
	if ((size_t)n <= s->cap_rows)
		return true;
	size_t row = (size_t)s->width * 4;
	for (int k = 0; k < 2; k++) {
		em_big_free(s->buf[k], s->cap_rows * row * sizeof(float));
		s->buf[k] = NULL;
	}
	s->cap_rows = 0;
	for (int k = 0; k < 2; k++)
		if (!(s->buf[k] = em_big_alloc((size_t)n * row * sizeof(float))))
			return false;
	s->cap_rows = (size_t)n;
	return true;
}

const float *em_resample_stream_get(void *stream, int y0, int n, float *scratch,
				    enum em_err *err)
{
	struct em_resample_stream *s = stream;
	enum em_err e = EM_OK;
	(void)scratch;
	bool hit = collect(s, y0, n, &e);
	if (hit) {
		s->cur = !s->cur; /* the worker filled the other buffer */
	} else {
		if (!reserve(s, n)) {
			*err = EM_ERR_NOMEM;
			return NULL;
		}
		e = run(s, y0, n, s->buf[s->cur]);
	}
	if (e != EM_OK) {
		*err = e;
		return NULL;
	}
	int next = y0 + n;
	if (s->started && next < s->height) {
		pthread_mutex_lock(&s->mu);
		s->job_y0 = next;
		s->job_n = s->height - next < n ? s->height - next : n;
		s->has_job = true;
		s->job_done = false;
		pthread_cond_broadcast(&s->cv);
		pthread_mutex_unlock(&s->mu);
	}
	return s->buf[s->cur];
}

double em_resample_stream_seconds(const struct em_resample_stream *s)
{
	return s->seconds;
}

void em_resample_stream_close(struct em_resample_stream *s)
{
	if (!s)
		return;
	if (s->started) {
		enum em_err e;
		collect(s, -1, 0, &e);
		pthread_mutex_lock(&s->mu);
		s->quit = true;
		pthread_cond_broadcast(&s->cv);
		pthread_mutex_unlock(&s->mu);
		pthread_join(s->thread, NULL);
	}
	size_t row = (size_t)s->width * 4;
	for (int k = 0; k < 2; k++)
		em_big_free(s->buf[k], s->cap_rows * row * sizeof(float));
	pthread_mutex_destroy(&s->mu);
	pthread_cond_destroy(&s->cv);
	free(s);
}
