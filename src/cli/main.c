/* main.c: the command table, global --help / --version, exit codes. */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "envmap/io.h"
#include "envmap/libs.h"

const struct cli_command *const cli_commands[] = {
	&cli_cmd_bake, &cli_cmd_convert, &cli_cmd_diff, &cli_cmd_info,
	&cli_cmd_lookup,
	&cli_cmd_prefilter,
	&cli_cmd_sh,
	&cli_cmd_dfg,
	&cli_cmd_merge,
	NULL,
};

static void usage(FILE *f)
{
	fputs("usage: envmap COMMAND [OPTIONS] [ARGS]\n"
	      "       envmap --help | --version | help COMMAND\n"
	      "\n"
	      "Commands:\n", f);
	for (size_t i = 0; cli_commands[i]; i++)
		fprintf(f, "  %-10s %s\n", cli_commands[i]->name, cli_commands[i]->summary);
	fputs("\nRun 'envmap COMMAND --help' for a command's options, "
	      "'man envmap' for all.\n", f);
}

static void version(void)
{
	printf("envmap %s\n", EM_VERSION);
	printf("OpenEXR %s, libpng %s, Embree %s\n", em_exr_version(),
	       em_png_version(), em_embree_version());
}

static const struct cli_command *find(const char *name)
{
	for (size_t i = 0; cli_commands[i]; i++)
		if (strcmp(cli_commands[i]->name, name) == 0)
			return cli_commands[i];
	return NULL;
}

static int finish(int rc)
{
	/* A failed write of help or version text is a failure too. */
	if (!cli_stdout_ok() && rc == EM_EXIT_OK)
		return EM_EXIT_FAIL;
	return rc;
}

/* Interrupted, or stdout is a pipe whose reader has gone (SIGPIPE: `envmap
 * lookup ... | head -1`): remove the half-written temporary file and exit
 * 128 + sig, quietly. SIGPIPE is caught even when the parent ignored it,
 * so a closed pipe always ends envmap the same way (141). */
static void on_signal(int sig)
{
	em_io_cleanup();
	_exit(128 + sig);
}

int main(int argc, char **argv)
{
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGPIPE, &sa, NULL);
	if (argc < 2) {
		usage(stderr);
		return EM_EXIT_USAGE;
	}
	const char *cmd = argv[1];
	if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
		usage(stdout);
		return finish(EM_EXIT_OK);
	}
	if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0) {
		version();
		return finish(EM_EXIT_OK);
	}
	if (strcmp(cmd, "help") == 0) {
		if (argc < 3) {
			usage(stdout);
			return finish(EM_EXIT_OK);
		}
		const struct cli_command *c = find(argv[2]);
		if (!c)
			return cli_usage_error(NULL, "'%s': unknown command",
					       argv[2]);
		cli_help(c, stdout);
		return finish(EM_EXIT_OK);
	}
	if (cmd[0] == '-')
		return cli_usage_error(NULL, "'%s': unknown option", cmd);
	const struct cli_command *c = find(cmd);
	if (!c)
		return cli_usage_error(NULL, "'%s': unknown command", cmd);
	return finish(c->run(argc - 1, argv + 1));
}
