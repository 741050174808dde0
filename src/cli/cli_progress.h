/* cli_progress.h: progress of a long run (bake) on stderr, from a thread
 * that looks at the driver's counter (progressive.h's em_progress). On a
 * terminal, one line rewritten in place about every 250 ms; into a file
 * or pipe, a whole line each time the work passes another 5%. It never
 * shows 100% before cli_progress_end, whose line is 100% and the whole
 * run's rate. Private to src/cli/. */
#ifndef ENVMAP_CLI_PROGRESS_H
#define ENVMAP_CLI_PROGRESS_H

#include <pthread.h>
#include <stdbool.h>
#include <stdint.h>

#include "envmap/progressive.h"

struct cli_progress {
	/* set by the caller */
	const char *what;         /* "bake": the line's subject */
	struct em_progress count; /* the driver's counter (total set first) */
	double seconds;           /* a time budget, counted as progress too; 0: none */
	bool tty;                 /* stderr is a terminal */
	uint64_t (*rays)(const void *ctx); /* rays traced so far, for the rate */
	const void *ctx;
	/* the thread's */
	double t0;
	bool stop;
	int step;
	pthread_mutex_t mu;
	pthread_cond_t cv;
	pthread_t thread;
};

/* Starts the thread (the clock from now); false if it cannot. */
bool cli_progress_start(struct cli_progress *p);
/* Stops it and prints the closing line: 100% and rays over seconds. */
void cli_progress_end(struct cli_progress *p, double seconds);

#endif
