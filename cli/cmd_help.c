/* cmd_help.c - transreg help [COMMAND]: print a manual page.  The man/
 * pages are compiled in (tools/man2c.sh), so that help works from the
 * build tree as well as installed; man(1) renders them ('man -l -' on
 * the page's source, MANPAGER=cat: printed, not paged), as 'man -l
 * man/PAGE' does (tests/cli/t_man.sh compares the words). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "cli/cli.h"

struct man_page {
	const char		*name;
	const char *const	*lines;
};

#include "man_pages.h"

static const struct man_page *
find_page(const char *name)
{
	const struct man_page *p;

	if (strncmp(name, "transreg-", 9) == 0)
		name += 9;
	for (p = man_pages; p->name != NULL; p++)
		if (strcmp(p->name, name) == 0)
			return p;
	return NULL;
}

/* The page's source on the standard input of man -l; its output is
 * ours. */
static int
show(const struct man_page *p)
{
	FILE *fp;
	size_t i;
	int st;

	fflush(stdout);
	if (setenv("MANPAGER", "cat", 1) < 0 ||
	    (fp = popen("man -l -", "w")) == NULL)
		return cli_error(CLI_EXIT_FAIL, "help: cannot run man(1)");
	signal(SIGPIPE, SIG_IGN);	/* man may stop reading */
	for (i = 0; p->lines[i] != NULL; i++)
		fprintf(fp, "%s\n", p->lines[i]);
	st = pclose(fp);
	if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
		return cli_error(CLI_EXIT_FAIL, "help: man(1) could not show "
		    "the page of '%s' (exit status %d; man-db installed?)",
		    p->name, st == -1 || !WIFEXITED(st) ? -1 :
		    WEXITSTATUS(st));
	return CLI_EXIT_OK;
}

int
cmd_help(int argc, char **argv, struct cli_ctx *ctx)
{
	const struct man_page *p;
	const char *name = argc > 1 ? argv[1] : "transreg";

	(void)ctx;
	if (argc > 2)
		return cli_usage_error("help", "one command at a time");
	if ((p = find_page(name)) == NULL)
		return cli_error(CLI_EXIT_USAGE, "no manual page for '%s'; see "
		    "'transreg --help'", name);
	return show(p);
}
