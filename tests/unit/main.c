/* main.c - runs every test in list.h, each in its own process so that a
 * crash counts as a failure, and prints "unit: N passed, N failed". */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/unit/test.h"

static const struct {
	const char *name;
	void (*fn)(void);
} tests[] = {
#define T(name) { #name, name },
#include "tests/unit/list.h"
#undef T
	{ NULL, NULL }
};

int test_failures;
static const char *srcdir = "tests";

void
test_fail(const char *file, int line, const char *fmt, ...)
{
	va_list ap;

	fprintf(stderr, "  %s:%d: ", file, line);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	test_failures++;
}

const char *
test_srcdir(void)
{
	return srcdir;
}

int
main(int argc, char **argv)
{
	int i, passed = 0, failed = 0, status;
	const char *only = argc > 1 ? argv[1] : NULL;
	pid_t pid;

	if (getenv("TR_TEST_SRCDIR") != NULL)
		srcdir = getenv("TR_TEST_SRCDIR");
	for (i = 0; tests[i].name != NULL; i++) {
		if (only != NULL && strstr(tests[i].name, only) == NULL)
			continue;
		fflush(stdout);
		if ((pid = fork()) < 0) {
			perror("fork");
			return 2;
		}
		if (pid == 0) {
			test_failures = 0;
			tests[i].fn();
			fflush(stdout);
			_exit(test_failures ? 1 : 0);
		}
		if (waitpid(pid, &status, 0) < 0) {
			perror("waitpid");
			return 2;
		}
		if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
			printf("ok %d - %s\n", passed + failed + 1, tests[i].name);
			passed++;
		} else {
			printf("not ok %d - %s%s\n", passed + failed + 1,
			    tests[i].name, WIFSIGNALED(status) ?
			    " (crashed)" : "");
			failed++;
		}
	}
	printf("unit: %d passed, %d failed\n", passed, failed);
	return failed ? 1 : 0;
}
