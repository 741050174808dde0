/* cli_diag.c: the one place messages are formatted. */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static void vmsg(const char *prefix, const char *fmt, va_list ap)
{
	/* One fprintf per message so concurrent processes do not interleave
	 * within a line. */
	char buf[2048];
	vsnprintf(buf, sizeof buf, fmt, ap);
	fprintf(stderr, "envmap: %s%s\n", prefix, buf);
}

void em_error(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vmsg("", fmt, ap);
	va_end(ap);
}

void em_warn(const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vmsg("warning: ", fmt, ap);
	va_end(ap);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vmsg("", fmt, ap);
	va_end(ap);
	fprintf(stderr, "try 'envmap %s%s--help'\n", cmd ? cmd : "",
		cmd ? " " : "");
	return EM_EXIT_USAGE;
}

static bool reported;

void cli_stdout_reported(void)
{
	reported = true;
	clearerr(stdout);
}

bool cli_stdout_ok(void)
{
	if (fflush(stdout) == 0 && !ferror(stdout))
		return true;
	int e = errno;
	char why[128];
	snprintf(why, sizeof why, "%s", e ? strerror(e) : "unknown");
	em_detail_tidy(why);
	if (!reported)
		em_error("'stdout': write error: %s", why);
	reported = true;
	return false;
}
