/*
 * gen_surf.c -- a sampled parametric surface as polygons, and its vertex
 * normals for smoothed shading (psurf).
 */
#include "gen.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A triangle with area, as the scene reader judges polygons: twice its
 * area well above the square of its size. */
int
gen_tri_ok(vec3 a, vec3 b, vec3 c)
{
	double size = fmax(v3_len(v3_sub(b, a)), v3_len(v3_sub(c, a)));

	return v3_len(v3_cross(v3_sub(b, a), v3_sub(c, a))) > 1e-9 * size * size;
}

long
gen_grid_at(const gen_grid *g, long i, long j)
{
	return i * (g->n + 1) + j;
}

static void
set_tri(gen_poly *p, long a, long b, long c)
{
	p->v[0] = a;
	p->v[1] = b;
	p->v[2] = c;
	p->nv = 3;
}

/*
 * The polygons of cell (i, j), corners in the order (s0,t0) (s1,t0)
 * (s1,t1) (s0,t1), so the normal follows dP/ds x dP/dt.  Coincident
 * corners (a pole, a seam) leave a triangle; a cell that is not planar,
 * or any cell when triangles_only, is split in two along its shorter
 * diagonal.  Returns the number of polygons (0 to 2).
 */
int
gen_cell_polys(const gen_grid *g, long i, long j, int triangles_only,
	gen_poly out[2])
{
	const long c[4] = { gen_grid_at(g, i, j), gen_grid_at(g, i + 1, j),
		gen_grid_at(g, i + 1, j + 1), gen_grid_at(g, i, j + 1) };
	const vec3 *pt = g->pt;
	long vi[4];
	vec3 v[4];
	int nv = 0, k, np = 0;

	for (k = 0; k < 4; k++) {
		vec3 p = pt[c[k]];

		if (nv > 0 && v3_len(v3_sub(p, v[nv - 1])) <= g->eps)
			continue;
		if (k == 3 && nv > 0 && v3_len(v3_sub(p, v[0])) <= g->eps)
			continue;
		vi[nv] = c[k];
		v[nv++] = p;
	}
	if (nv < 3)
		return 0;
	if (nv == 3) {
		if (!gen_tri_ok(v[0], v[1], v[2]))
			return 0;
		set_tri(&out[0], vi[0], vi[1], vi[2]);
		return 1;
	}
	{
		vec3 n = v3_add(v3_cross(v3_sub(v[1], v[0]), v3_sub(v[2], v[0])),
			v3_cross(v3_sub(v[2], v[0]), v3_sub(v[3], v[0])));
		vec3 cen = v3_scale(v3_add(v3_add(v[0], v[1]), v3_add(v[2], v[3])),
			0.25);
		double d02 = v3_len(v3_sub(v[2], v[0]));
		double d13 = v3_len(v3_sub(v[3], v[1]));
		int planar = !triangles_only && v3_normalize(&n) == 0;
		int t[2][3];

		/* planar: every corner within 1e-6 of the cell's size from the
		 * plane through the centroid */
		for (k = 0; k < 4 && planar; k++)
			planar = fabs(v3_dot(v3_sub(v[k], cen), n)) <=
				1e-6 * fmax(d02, d13);
		if (planar && gen_tri_ok(v[0], v[1], v[2]) &&
		    gen_tri_ok(v[0], v[2], v[3])) {
			for (k = 0; k < 4; k++)
				out[0].v[k] = vi[k];
			out[0].nv = 4;
			return 1;
		}
		if (d02 <= d13) {
			t[0][0] = 0; t[0][1] = 1; t[0][2] = 2;
			t[1][0] = 0; t[1][1] = 2; t[1][2] = 3;
		} else {
			t[0][0] = 0; t[0][1] = 1; t[0][2] = 3;
			t[1][0] = 1; t[1][1] = 2; t[1][2] = 3;
		}
		for (k = 0; k < 2; k++)
			if (gen_tri_ok(v[t[k][0]], v[t[k][1]], v[t[k][2]]))
				set_tri(&out[np++], vi[t[k][0]], vi[t[k][1]],
					vi[t[k][2]]);
	}
	return np;
}

/* ---- vertex normals ---------------------------------------------------- */

/* Step of the differences in s and t. */
#define FD_STEP 1e-5

/*
 * dP/du at (s, t) along parameter axis (0 s, 1 t): central differences
 * inside [0, 1], one-sided of second order at its ends or where the
 * surface is not defined on one side.  Returns 0, or -1 when no
 * difference could be evaluated.
 */
static int
surf_deriv(gen_surf_fn surf, void *ud, double s, double t, int axis,
	vec3 *d)
{
	const double h = FD_STEP, u = axis == 0 ? s : t;
	double du[2] = { 0, 0 };
	vec3 a, b, c;
	err_rec scratch;
	int side;

	err_clear(&scratch);
	du[axis] = h;
	if (u - h >= 0 && u + h <= 1 &&
	    surf(ud, s + du[0], t + du[1], &a, &scratch) == ERR_OK &&
	    surf(ud, s - du[0], t - du[1], &b, &scratch) == ERR_OK) {
		*d = v3_scale(v3_sub(a, b), 1 / (2 * h));
		return 0;
	}
	/* (-3 P(u) + 4 P(u + h) - P(u + 2h)) / 2h, forward then backward */
	for (side = 1; side >= -1; side -= 2) {
		double f = side;

		if (u + 2 * f * h < 0 || u + 2 * f * h > 1)
			continue;
		if (surf(ud, s, t, &a, &scratch) == ERR_OK &&
		    surf(ud, s + f * du[0], t + f * du[1], &b,
		    &scratch) == ERR_OK &&
		    surf(ud, s + 2 * f * du[0], t + 2 * f * du[1], &c,
		    &scratch) == ERR_OK) {
			*d = v3_scale(v3_sub(v3_sub(v3_scale(b, 4),
				v3_scale(a, 3)), c), f / (2 * h));
			return 0;
		}
	}
	return -1;
}

/* The surface's unit normal dP/ds x dP/dt at (s, t), or -1 where it is
 * undefined: a derivative below the rounding of the differences
 * (scale is the size of the surface), or the two nearly parallel. */
static int
surf_normal(gen_surf_fn surf, void *ud, double s, double t,
	double scale, vec3 *n)
{
	vec3 ds, dt;
	double ls, lt;

	if (surf_deriv(surf, ud, s, t, 0, &ds) != 0 ||
	    surf_deriv(surf, ud, s, t, 1, &dt) != 0)
		return -1;
	ls = v3_len(ds);
	lt = v3_len(dt);
	if (!(ls > 1e-7 * scale) || !(lt > 1e-7 * scale))
		return -1;
	*n = v3_cross(ds, dt);
	if (!(v3_len(*n) > 1e-6 * ls * lt))
		return -1;
	return v3_normalize(n);
}

static long
uf_find(long *parent, long a)
{
	while (parent[a] != a) {
		parent[a] = parent[parent[a]];
		a = parent[a];
	}
	return a;
}

static void
uf_join(long *parent, long a, long b)
{
	a = uf_find(parent, a);
	b = uf_find(parent, b);
	if (a != b)
		parent[a < b ? b : a] = a < b ? a : b;
}

/* A value as the output writes it, so what is computed from the
 * vertices is computed from what a renderer reads. */
double
gen_as_written(double x)
{
	char buf[40];

	snprintf(buf, sizeof buf, "%.12g", x);
	return strtod(buf, NULL);
}

/* The triangle as written, and its normal (e1 x e2, not unit); 0 when
 * it keeps an area after rounding. */
int
gen_written_tri(const gen_grid *g, const gen_poly *p, vec3 v[3], vec3 *nf)
{
	int k;

	for (k = 0; k < 3; k++) {
		vec3 q = g->pt[p->v[k]];

		v[k] = v3(gen_as_written(q.x), gen_as_written(q.y), gen_as_written(q.z));
	}
	*nf = v3_cross(v3_sub(v[1], v[0]), v3_sub(v[2], v[0]));
	return gen_tri_ok(v[0], v[1], v[2]) ? 0 : -1;
}

/*
 * Vertex normals from the surface's derivatives; where those fail (a
 * pole, a collapsed edge), the normalised sum of the unit normals of the
 * triangles at the point, gathered over the grid points that the cells
 * merge into it.
 */
int
gen_vertex_normals(const gen_grid *g, gen_surf_fn surf, void *ud,
	double scale, gen_normals *nm,
	err_rec *e)
{
	long np = (g->m + 1) * (g->n + 1), nfail = 0, i, j, k;
	long *parent = NULL;
	vec3 *sum = NULL;

	nm->n = malloc((size_t)np * sizeof *nm->n);
	nm->have = malloc((size_t)np);
	if (nm->n == NULL || nm->have == NULL)
		return err_set(e, ERR_NOMEM, "out of memory for normals");
	for (i = 0; i <= g->m; i++)
		for (j = 0; j <= g->n; j++) {
			k = gen_grid_at(g, i, j);
			nm->have[k] = surf_normal(surf, ud, (double)i / (double)g->m,
				(double)j / (double)g->n, scale, &nm->n[k]) == 0;
			nfail += !nm->have[k];
		}
	if (nfail == 0)
		return ERR_OK;

	parent = malloc((size_t)np * sizeof *parent);
	sum = calloc((size_t)np, sizeof *sum);
	if (parent == NULL || sum == NULL) {
		free(parent);
		free(sum);
		return err_set(e, ERR_NOMEM, "out of memory for normals");
	}
	for (k = 0; k < np; k++)
		parent[k] = k;
	for (i = 0; i <= g->m; i++)
		for (j = 0; j <= g->n; j++) {
			k = gen_grid_at(g, i, j);
			if (i < g->m && v3_len(v3_sub(g->pt[k],
			    g->pt[gen_grid_at(g, i + 1, j)])) <= g->eps)
				uf_join(parent, k, gen_grid_at(g, i + 1, j));
			if (j < g->n && v3_len(v3_sub(g->pt[k],
			    g->pt[gen_grid_at(g, i, j + 1)])) <= g->eps)
				uf_join(parent, k, gen_grid_at(g, i, j + 1));
		}
	for (i = 0; i < g->m; i++)
		for (j = 0; j < g->n; j++) {
			gen_poly p[2];
			int ntri = gen_cell_polys(g, i, j, 1, p), t, c;

			for (t = 0; t < ntri; t++) {
				vec3 v[3], nf;

				if (gen_written_tri(g, &p[t], v, &nf) != 0 ||
				    v3_normalize(&nf) != 0)
					continue;
				for (c = 0; c < 3; c++)
					if (!nm->have[p[t].v[c]]) {
						long r = uf_find(parent, p[t].v[c]);

						sum[r] = v3_add(sum[r], nf);
					}
			}
		}
	for (k = 0; k < np; k++)
		if (!nm->have[k]) {
			nm->n[k] = sum[uf_find(parent, k)];
			nm->have[k] = v3_normalize(&nm->n[k]) == 0;
		}
	free(parent);
	free(sum);
	return ERR_OK;
}

void
gen_normals_free(gen_normals *nm)
{
	free(nm->n);
	free(nm->have);
	nm->n = NULL;
	nm->have = NULL;
}

/*
 * The barycentric coordinates of a point P of the triangle's plane are
 * b1 = w1.(P - p0), b2 = w2.(P - p0) with w1 = e2 x N / |N|^2,
 * w2 = N x e1 / |N|^2 (N = e1 x e2), affine functionals of P; the vertex
 * normals are each replaced by the face's where they lie on its other
 * side (a fold).
 */
void
gen_smooth_tri(const gen_grid *g, const gen_normals *nm, const gen_poly *p,
	gen_tri *t)
{
	vec3 nf, unit;
	double nn;
	int k;

	(void)gen_written_tri(g, p, t->v, &nf);
	nn = v3_dot(nf, nf);
	t->w[0] = v3_scale(v3_cross(v3_sub(t->v[2], t->v[0]), nf), 1 / nn);
	t->w[1] = v3_scale(v3_cross(nf, v3_sub(t->v[1], t->v[0])), 1 / nn);
	for (k = 0; k < 2; k++)
		t->w0[k] = 0.0 - v3_dot(t->v[0], t->w[k]);
	unit = v3_scale(nf, 1 / sqrt(nn));
	for (k = 0; k < 3; k++) {
		long q = p->v[k];

		t->n[k] = nm->have[q] && v3_dot(nm->n[q], unit) > 0 ?
			nm->n[q] : unit;
		/* no "-0" in the output */
		t->n[k] = v3_add(t->n[k], v3(0, 0, 0));
	}
}
