#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

void
test_assert_close(double a, double b, double abs_tol, double rel_tol,
	const char *expr_a, const char *expr_b, const char *file, int line)
{
	double scale = fmax(fabs(a), fabs(b));

	if (isfinite(a) && isfinite(b) &&
	    fabs(a - b) <= abs_tol + rel_tol * scale)
		return;
	print_error("%s = %.17g and %s = %.17g differ by %.3g "
		"(allowed %.3g + %.3g rel)\n", expr_a, a, expr_b, b,
		fabs(a - b), abs_tol, rel_tol);
	_fail(file, line);
}

const char *
test_path(const char *rel)
{
	static char path[4][1024];
	static int k;
	const char *top = getenv("TOP");

	k = (k + 1) % 4;
	snprintf(path[k], sizeof path[k], "%s/%s", top != NULL ? top : ".", rel);
	return path[k];
}

vec3
dir_polar(double theta_deg, double phi_deg)
{
	double t = theta_deg * NUM_DEGREE, p = phi_deg * NUM_DEGREE;

	return v3(sin(t) * cos(p), sin(t) * sin(p), cos(t));
}

FILE *
test_unwritable_stream(void)
{
	char path[] = "/tmp/gonio_testXXXXXX";
	int fd = mkstemp(path);
	FILE *fp;

	assert_true(fd >= 0);
	close(fd);
	fp = fopen(path, "r");
	unlink(path);
	assert_non_null(fp);
	return fp;
}
