/* bench_run.c - run one command and report its wall time and peak
 * resident set size, for the whole-process rows of bench/run.sh.
 * Usage: bench-run COMMAND [ARG...]
 *   Runs COMMAND (PATH is searched) with its stdout and stderr as they
 *   are, waits for it, and prints on stderr one line
 *   "bench-run: wall_s=S maxrss_kib=K cpu_s=C" (wall clock of the child
 *   from fork to exit, CLOCK_MONOTONIC; ru_maxrss of the child from
 *   wait4; its user + system CPU time, which a loaded machine disturbs
 *   less than the wall clock).
 *   Exits with the command's status (1 when it was killed by a signal,
 *   127 when it could not be run). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int
main(int argc, char **argv)
{
	struct rusage ru;
	double t0, t1;
	pid_t pid;
	int status;

	if (argc < 2) {
		fprintf(stderr, "usage: bench-run COMMAND [ARG...]\n");
		return 2;
	}
	t0 = now_s();
	if ((pid = fork()) < 0) {
		perror("bench-run: fork");
		return 127;
	}
	if (pid == 0) {
		execvp(argv[1], argv + 1);
		fprintf(stderr, "bench-run: '%s': %s\n", argv[1],
		    strerror(errno));
		_exit(127);
	}
	while (wait4(pid, &status, 0, &ru) < 0)
		if (errno != EINTR) {
			perror("bench-run: wait4");
			return 127;
		}
	t1 = now_s();
	fprintf(stderr, "bench-run: wall_s=%.6f maxrss_kib=%ld cpu_s=%.6f\n",
	    t1 - t0, ru.ru_maxrss, (double)ru.ru_utime.tv_sec +
	    1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
	    1e-6 * (double)ru.ru_stime.tv_usec);
	if (WIFEXITED(status))
		return WEXITSTATUS(status);
	return 1;
}
