/*
 * testutil.h -- helpers shared by the cmocka unit tests.
 *
 * Debian's cmocka 1.1.5 has no double comparison, so assert_close checks
 * |a - b| <= abs + rel * max(|a|, |b|) and prints both values on failure.
 * Also: files of the source tree (test_path), directions from polar
 * angles (dir_polar) and a stream every write to which fails
 * (test_unwritable_stream).
 */
#ifndef GONIO_TESTUTIL_H
#define GONIO_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#include "base/num.h"

void test_assert_close(double a, double b, double abs_tol, double rel_tol,
	const char *expr_a, const char *expr_b, const char *file, int line);

#define assert_close(a, b, abs_tol, rel_tol) \
	test_assert_close((a), (b), (abs_tol), (rel_tol), #a, #b, __FILE__, __LINE__)

/* Fail unless x is finite. */
#define assert_finite(x) \
	test_assert_close((x), (x), 0.0, 0.0, #x, #x, __FILE__, __LINE__)

/* rel (a path in the source tree) under $TOP, or under . when TOP is
 * unset.  The result lives until the fourth call after this one. */
const char *test_path(const char *rel);

/* The unit vector at polar angle theta and azimuth phi (degrees) in the
 * local frame, normal +z. */
vec3 dir_polar(double theta_deg, double phi_deg);

/* A stream on which every write fails (a temporary file opened for
 * reading, already removed): write errors without a full disk.  Fails
 * the test when it cannot be made; fclose it. */
FILE *test_unwritable_stream(void);

#endif
