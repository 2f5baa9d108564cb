#include "meter_int.h"

#include <math.h>
#include <stdlib.h>

/* Cuts closer than this (tangent units) are merged. */
#define MAP_MERGE 1e-13

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Distance from x to the interval [a, b]. */
static double
gap(double x, double a, double b)
{
	return x < a ? a - x : x > b ? x - b : 0.0;
}

int
axis_map_build(axis_map *m, double lo, double hi, const double *cuts,
	int ncut, const map_feature *f, int nf)
{
	double x[MAP_MAX_SEGS + 1], u = 0.0;
	int nx = 0, i, j;

	x[nx++] = lo;
	for (i = 0; i < ncut && nx < MAP_MAX_SEGS; i++)
		if (isfinite(cuts[i]) && cuts[i] > lo + MAP_MERGE &&
		    cuts[i] < hi - MAP_MERGE)
			x[nx++] = cuts[i];
	qsort(x + 1, (size_t)(nx - 1), sizeof x[0], cmp_double);
	/* merge near-duplicates */
	for (i = j = 1; i < nx; i++)
		if (x[i] - x[j - 1] > MAP_MERGE)
			x[j++] = x[i];
	nx = j;
	if (hi - x[nx - 1] <= MAP_MERGE)
		nx--;
	x[nx++] = hi;

	m->n = nx - 1;
	m->odd = 0;
	for (i = 0; i < m->n; i++) {
		map_seg *sg = &m->seg[i];
		double best = (double)INFINITY;
		int k = -1;

		sg->x0 = x[i];
		sg->x1 = x[i + 1];
		for (j = 0; j < nf; j++) {
			double d = gap(f[j].c, sg->x0, sg->x1);

			if (d <= f[j].reach && d < best) {
				best = d;
				k = j;
			}
		}
		sg->u0 = u;
		if (k >= 0) {
			sg->c = f[k].c;
			sg->s = f[k].s;
			sg->t0 = atan((sg->x0 - sg->c) / sg->s);
			u += atan((sg->x1 - sg->c) / sg->s) - sg->t0;
		} else {
			sg->c = 0.0;
			sg->s = 0.0;
			sg->t0 = 0.0;
			u += sg->x1 - sg->x0;
		}
		sg->u1 = u;
	}
	return m->n;
}

int
axis_map_build_odd(axis_map *m, double hi, const double *cuts, int ncut,
	const map_feature *f, int nf)
{
	axis_map_build(m, 0.0, hi, cuts, ncut, f, nf);
	m->odd = 1;
	return m->n;
}

int
axis_map_edges(const axis_map *m, double *u)
{
	int i, n = 0;

	if (m->odd) {
		const map_seg *s0 = &m->seg[0];
		int across = s0->s == 0.0 || s0->c == 0.0;

		for (i = m->n - 1; i >= (across ? 0 : -1); i--)
			u[n++] = i >= 0 ? -m->seg[i].u1 : 0.0;
		for (i = 0; i < m->n; i++)
			u[n++] = m->seg[i].u1;
		return n;
	}
	for (i = 0; i < m->n; i++)
		u[n++] = m->seg[i].u0;
	u[n++] = m->seg[m->n - 1].u1;
	return n;
}

static double
half_map_x(const axis_map *m, double u, double *dxdu)
{
	const map_seg *sg = &m->seg[0];
	double t, x;
	int i;

	for (i = 1; i < m->n && u >= m->seg[i].u0; i++)
		sg = &m->seg[i];
	if (sg->s == 0.0) {
		*dxdu = 1.0;
		x = sg->x0 + (u - sg->u0);
	} else {
		t = tan(u - sg->u0 + sg->t0);
		*dxdu = sg->s * (1.0 + t * t);
		x = sg->c + sg->s * t;
	}
	/* keep rounding from stepping outside the segment */
	return x < sg->x0 ? sg->x0 : x > sg->x1 ? sg->x1 : x;
}

double
axis_map_x(const axis_map *m, double u, double *dxdu)
{
	if (m->odd && u < 0.0)
		return -half_map_x(m, -u, dxdu);
	return half_map_x(m, u, dxdu);
}
