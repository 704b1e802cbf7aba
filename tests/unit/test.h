/* test.h - a minimal unit-test harness.  Each test is a void function
 * listed in tests/unit/list.h as T(name); CHECK_* record failures and
 * carry on. */
#ifndef TR_TESTS_TEST_H
#define TR_TESTS_TEST_H

#include <math.h>
#include <stdio.h>
#include <string.h>

extern int test_failures;	/* failures in the current test */

void	test_fail(const char *file, int line, const char *fmt, ...)
	    __attribute__((format(printf, 3, 4)));
/* Directory with test inputs (tests/), set by the runner. */
const char *test_srcdir(void);

#define CHECK(c) do { if (!(c)) test_fail(__FILE__, __LINE__, "%s", #c); \
	} while (0)
#define CHECK_INT(a, b) do { long long a_ = (long long)(a), \
	b_ = (long long)(b); if (a_ != b_) test_fail(__FILE__, __LINE__, \
	"%s == %lld, expected %lld", #a, a_, b_); } while (0)
#define CHECK_STR(a, b) do { const char *a_ = (a), *b_ = (b); \
	if (a_ == NULL || b_ == NULL || strcmp(a_, b_) != 0) \
	test_fail(__FILE__, __LINE__, "%s == \"%s\", expected \"%s\"", #a, \
	a_ ? a_ : "(null)", b_ ? b_ : "(null)"); } while (0)
#define CHECK_CONTAINS(a, b) do { const char *a_ = (a), *b_ = (b); \
	if (a_ == NULL || strstr(a_, b_) == NULL) \
	test_fail(__FILE__, __LINE__, "%s == \"%s\", lacks \"%s\"", #a, \
	a_ ? a_ : "(null)", b_); } while (0)
#define CHECK_NEAR(a, b, tol) do { double a_ = (a), b_ = (b); \
	if (!(fabs(a_ - b_) <= (tol))) test_fail(__FILE__, __LINE__, \
	"%s == %.9g, expected %.9g +- %g", #a, a_, b_, (double)(tol)); \
	} while (0)

/* Prototypes of every test. */
#define T(name) void name(void);
#include "tests/unit/list.h"
#undef T

#endif
