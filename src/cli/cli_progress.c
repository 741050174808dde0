/* cli_progress.c: progress of a long run on stderr (cli_progress.h). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <time.h>

#include "cli_progress.h"
#include "envmap/clock.h"

enum { STEP = 5 };

static void progress_line(const struct cli_progress *p, double pct, double rate,
			  const char *tail)
{
	if (p->tty) /* padded: a shorter line must cover the one before */
		fprintf(stderr, "\renvmap: %s: %3.0f%%  %.1f Mrays/s  %-16s", p->what, pct,
			rate / 1e6, tail);
	else
		fprintf(stderr, "envmap: %s: %.0f%%  %.1f Mrays/s  %s\n", p->what, pct,
			rate / 1e6, tail);
}

static void *progress_main(void *arg)
{
	struct cli_progress *p = arg;
	pthread_mutex_lock(&p->mu);
	while (!p->stop) {
		struct timespec ts;
		clock_gettime(CLOCK_REALTIME, &ts);
		ts.tv_nsec += 250000000;
		ts.tv_sec += ts.tv_nsec / 1000000000;
		ts.tv_nsec %= 1000000000;
		pthread_cond_timedwait(&p->cv, &p->mu, &ts);
		if (p->stop)
			break;
		double total = (double)atomic_load(&p->count.total);
		double dt = em_clock_now() - p->t0;
		double done = total > 0 ? (double)atomic_load(&p->count.done) / total : 0;
		if (p->seconds > 0)
			done = fmax(done, dt / p->seconds);
		done = fmin(done, 0.99); /* 100% is the end's */
		double eta = done > 0 ? dt * (1 - done) / done : 0;
		char tail[64];
		snprintf(tail, sizeof tail, "ETA %.0f s", eta);
		if (p->tty || (int)(100 * done) / STEP > p->step) {
			p->step = (int)(100 * done) / STEP;
			progress_line(p, p->tty ? 100 * done : STEP * p->step,
				      (double)p->rays(p->ctx) / dt, tail);
		}
	}
	pthread_mutex_unlock(&p->mu);
	return NULL;
}

bool cli_progress_start(struct cli_progress *p)
{
	p->step = 0;
	p->stop = false;
	pthread_mutex_init(&p->mu, NULL);
	pthread_cond_init(&p->cv, NULL);
	p->t0 = em_clock_now();
	return pthread_create(&p->thread, NULL, progress_main, p) == 0;
}

void cli_progress_end(struct cli_progress *p, double seconds)
{
	pthread_mutex_lock(&p->mu);
	p->stop = true;
	pthread_cond_signal(&p->cv);
	pthread_mutex_unlock(&p->mu);
	pthread_join(p->thread, NULL);
	pthread_mutex_destroy(&p->mu);
	pthread_cond_destroy(&p->cv);
	char tail[64];
	snprintf(tail, sizeof tail, "%.1f s", seconds);
	progress_line(p, 100, seconds > 0 ? (double)p->rays(p->ctx) / seconds : 0, tail);
	if (p->tty)
		fputs("\n", stderr);
}

