/*
 * gen_rev.c -- the smoothed normals of a surface of revolution's steps
 * (revolve -smooth).
 */
#include "gen.h"

#include <math.h>
#include <string.h>

/* Neighbouring segments whose normals differ by more than 60 degrees keep
 * the crease (a rim, the edge of a base). */
#define CREASE_COS 0.5

static void
blend(const double a[2], const double b[2], double out[2])
{
	double x = a[0] + b[0], y = a[1] + b[1], len = sqrt(x * x + y * y);

	out[0] = x / len;
	out[1] = y / len;
}

void
gen_rev_normals(const double *z, const double *r, long nseg, double eps,
	gen_seg *sn)
{
	long i;

	for (i = 1; i <= nseg; i++) {
		double dr = r[i] - r[i - 1], dz = z[i] - z[i - 1];
		double len = sqrt(dr * dr + dz * dz);
		gen_seg *s = &sn[i];

		/* the main loop's tests, on the same values */
		s->ok = fabs(dz) > eps && !(r[i] <= eps && r[i - 1] <= eps);
		if (!s->ok)
			continue;
		s->m[0] = dz / len;
		s->m[1] = -dr / len;
		memcpy(s->n0, s->m, sizeof s->m);
		memcpy(s->n1, s->m, sizeof s->m);
	}
	for (i = 1; i < nseg; i++) {
		gen_seg *a = &sn[i], *b = &sn[i + 1];

		if (a->ok && b->ok &&
		    a->m[0] * b->m[0] + a->m[1] * b->m[1] >= CREASE_COS) {
			blend(a->m, b->m, a->n1);
			memcpy(b->n0, a->n1, sizeof a->n1);
		}
	}
	/* Where a step ends on the axis the surface goes on as the step's
	 * mirror image across it: a smooth pole has the axis as its normal,
	 * a sharp apex keeps its crease. */
	for (i = 1; i <= nseg; i++) {
		gen_seg *s = &sn[i];
		double mirror[2];

		if (!s->ok)
			continue;
		mirror[0] = -s->m[0];
		mirror[1] = s->m[1];
		if (s->m[0] * mirror[0] + s->m[1] * mirror[1] < CREASE_COS)
			continue;
		if (r[i - 1] <= eps)
			blend(s->m, mirror, s->n0);
		if (r[i] <= eps)
			blend(s->m, mirror, s->n1);
	}
}

int
gen_rev_smoothed(const gen_seg *s)
{
	return s->n0[0] != s->m[0] || s->n0[1] != s->m[1] ||
		s->n1[0] != s->m[0] || s->n1[1] != s->m[1];
}
