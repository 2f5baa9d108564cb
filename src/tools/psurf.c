/*
 * psurf -- a parametric surface x(s,t), y(s,t), z(s,t) as Radiance
 * polygons over an m by n grid, with expressions in the .cal language
 * (the scheme of Radiance's gensurf); with -s, triangles whose shading
 * normals a texfunc with cal/smooth.cal interpolates.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/num.h"
#include "base/parse.h"
#include "tool.h"

static const char *const prog = "psurf";

#define MAX_GRID 4096L

static vec3
vminus(vec3 a, vec3 b)
{
	return v3_sub(a, b);
}

/* A triangle with area, as the scene reader judges polygons: twice its
 * area well above the square of its size. */
static int
tri_ok(vec3 a, vec3 b, vec3 c)
{
	double size = fmax(v3_len(vminus(b, a)), v3_len(vminus(c, a)));

	return v3_len(v3_cross(vminus(b, a), vminus(c, a))) > 1e-9 * size * size;
}

/* The sampled surface: (m + 1) x (n + 1) points, s major. */
typedef struct grid {
	const vec3 *pt;
	long m, n;
	double eps;             /* corners closer than this are the same */
} grid;

static long
vtx(const grid *g, long i, long j)
{
	return i * (g->n + 1) + j;
}

/* A polygon of a cell, as indices of grid points. */
typedef struct cell_poly {
	long v[4];
	int nv;
} cell_poly;

static void
set_tri(cell_poly *p, long a, long b, long c)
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
static int
cell_polys(const grid *g, long i, long j, int triangles_only,
	cell_poly out[2])
{
	const long c[4] = { vtx(g, i, j), vtx(g, i + 1, j),
		vtx(g, i + 1, j + 1), vtx(g, i, j + 1) };
	const vec3 *pt = g->pt;
	long vi[4];
	vec3 v[4];
	int nv = 0, k, np = 0;

	for (k = 0; k < 4; k++) {
		vec3 p = pt[c[k]];

		if (nv > 0 && v3_len(vminus(p, v[nv - 1])) <= g->eps)
			continue;
		if (k == 3 && nv > 0 && v3_len(vminus(p, v[0])) <= g->eps)
			continue;
		vi[nv] = c[k];
		v[nv++] = p;
	}
	if (nv < 3)
		return 0;
	if (nv == 3) {
		if (!tri_ok(v[0], v[1], v[2]))
			return 0;
		set_tri(&out[0], vi[0], vi[1], vi[2]);
		return 1;
	}
	{
		vec3 n = v3_add(v3_cross(vminus(v[1], v[0]), vminus(v[2], v[0])),
			v3_cross(vminus(v[2], v[0]), vminus(v[3], v[0])));
		vec3 cen = v3_scale(v3_add(v3_add(v[0], v[1]), v3_add(v[2], v[3])),
			0.25);
		double d02 = v3_len(vminus(v[2], v[0]));
		double d13 = v3_len(vminus(v[3], v[1]));
		int planar = !triangles_only && v3_normalize(&n) == 0;
		int t[2][3];

		/* planar: every corner within 1e-6 of the cell's size from the
		 * plane through the centroid */
		for (k = 0; k < 4 && planar; k++)
			planar = fabs(v3_dot(vminus(v[k], cen), n)) <=
				1e-6 * fmax(d02, d13);
		if (planar && tri_ok(v[0], v[1], v[2]) &&
		    tri_ok(v[0], v[2], v[3])) {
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
			if (tri_ok(v[t[k][0]], v[t[k][1]], v[t[k][2]]))
				set_tri(&out[np++], vi[t[k][0]], vi[t[k][1]],
					vi[t[k][2]]);
	}
	return np;
}

static void
print_poly(const char *mat, const char *name, long id, const grid *g,
	const cell_poly *p)
{
	int k;

	printf("\n%s polygon %s.%ld\n0\n0\n%d\n", mat, name, id, 3 * p->nv);
	for (k = 0; k < p->nv; k++) {
		vec3 v = g->pt[p->v[k]];

		printf("\t%.12g %.12g %.12g\n", v.x, v.y, v.z);
	}
}

/* ---- smoothed normals (-s) ---------------------------------------------- */

/* Step of the differences in s and t. */
#define FD_STEP 1e-5

/* The vertex normals: unit, or absent (have[k] 0) where the surface's
 * own normal is undefined and no triangle touches the point. */
typedef struct normals {
	vec3 *n;
	unsigned char *have;
} normals;

/* A point of the surface, without the -t offset; 0 or a status. */
static int
surf_at(tool_gen *gen, double s, double t, vec3 *p, err_rec *e)
{
	double st[2], v[3];
	int rc;

	st[0] = s;
	st[1] = t;
	if ((rc = tool_gen_eval(gen, st, v, e)) != ERR_OK)
		return rc;
	*p = v3(v[0], v[1], v[2]);
	return ERR_OK;
}

/*
 * dP/du at (s, t) along parameter axis (0 s, 1 t): central differences
 * inside [0, 1], one-sided of second order at its ends or where the
 * surface is not defined on one side.  Returns 0, or -1 when no
 * difference could be evaluated.
 */
static int
surf_deriv(tool_gen *gen, double s, double t, int axis, vec3 *d)
{
	const double h = FD_STEP, u = axis == 0 ? s : t;
	double du[2] = { 0, 0 };
	vec3 a, b, c;
	err_rec scratch;
	int side;

	err_clear(&scratch);
	du[axis] = h;
	if (u - h >= 0 && u + h <= 1 &&
	    surf_at(gen, s + du[0], t + du[1], &a, &scratch) == ERR_OK &&
	    surf_at(gen, s - du[0], t - du[1], &b, &scratch) == ERR_OK) {
		*d = v3_scale(vminus(a, b), 1 / (2 * h));
		return 0;
	}
	/* (-3 P(u) + 4 P(u + h) - P(u + 2h)) / 2h, forward then backward */
	for (side = 1; side >= -1; side -= 2) {
		double f = side;

		if (u + 2 * f * h < 0 || u + 2 * f * h > 1)
			continue;
		if (surf_at(gen, s, t, &a, &scratch) == ERR_OK &&
		    surf_at(gen, s + f * du[0], t + f * du[1], &b,
		    &scratch) == ERR_OK &&
		    surf_at(gen, s + 2 * f * du[0], t + 2 * f * du[1], &c,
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
surf_normal(tool_gen *gen, double s, double t, double scale, vec3 *n)
{
	vec3 ds, dt;
	double ls, lt;

	if (surf_deriv(gen, s, t, 0, &ds) != 0 ||
	    surf_deriv(gen, s, t, 1, &dt) != 0)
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
static double
as_written(double x)
{
	char buf[40];

	snprintf(buf, sizeof buf, "%.12g", x);
	return strtod(buf, NULL);
}

/* The triangle as written, and its normal (e1 x e2, not unit); 0 when
 * it keeps an area after rounding. */
static int
written_tri(const grid *g, const cell_poly *p, vec3 v[3], vec3 *nf)
{
	int k;

	for (k = 0; k < 3; k++) {
		vec3 q = g->pt[p->v[k]];

		v[k] = v3(as_written(q.x), as_written(q.y), as_written(q.z));
	}
	*nf = v3_cross(vminus(v[1], v[0]), vminus(v[2], v[0]));
	return tri_ok(v[0], v[1], v[2]) ? 0 : -1;
}

/*
 * Vertex normals from the surface's derivatives; where those fail (a
 * pole, a collapsed edge), the normalised sum of the unit normals of the
 * triangles at the point, gathered over the grid points that the cells
 * merge into it.
 */
static int
vertex_normals(const grid *g, tool_gen *gen, double scale, normals *nm,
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
			k = vtx(g, i, j);
			nm->have[k] = surf_normal(gen, (double)i / (double)g->m,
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
			k = vtx(g, i, j);
			if (i < g->m && v3_len(vminus(g->pt[k],
			    g->pt[vtx(g, i + 1, j)])) <= g->eps)
				uf_join(parent, k, vtx(g, i + 1, j));
			if (j < g->n && v3_len(vminus(g->pt[k],
			    g->pt[vtx(g, i, j + 1)])) <= g->eps)
				uf_join(parent, k, vtx(g, i, j + 1));
		}
	for (i = 0; i < g->m; i++)
		for (j = 0; j < g->n; j++) {
			cell_poly p[2];
			int ntri = cell_polys(g, i, j, 1, p), t, c;

			for (t = 0; t < ntri; t++) {
				vec3 v[3], nf;

				if (written_tri(g, &p[t], v, &nf) != 0 ||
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

/*
 * A triangle with its texfunc: the barycentric coordinates of a point P
 * of its plane are b1 = w1.(P - p0), b2 = w2.(P - p0) with w1 = e2 x N /
 * |N|^2, w2 = N x e1 / |N|^2 (N = e1 x e2), written as affine functionals
 * of P; then the vertex normals, each replaced by the face's where it
 * lies on the other side (a fold).  The functionals get every digit:
 * their terms are the triangle's distance from the origin over its size.
 */
static void
print_smooth_tri(const char *mat, const char *name, long id, const grid *g,
	const normals *nm, const cell_poly *p)
{
	vec3 v[3], nf, unit, w1, w2, vn[3];
	double nn;
	int k;

	(void)written_tri(g, p, v, &nf);
	nn = v3_dot(nf, nf);
	w1 = v3_scale(v3_cross(vminus(v[2], v[0]), nf), 1 / nn);
	w2 = v3_scale(v3_cross(nf, vminus(v[1], v[0])), 1 / nn);
	unit = v3_scale(nf, 1 / sqrt(nn));
	for (k = 0; k < 3; k++) {
		long q = p->v[k];

		vn[k] = nm->have[q] && v3_dot(nm->n[q], unit) > 0 ?
			nm->n[q] : unit;
		/* no "-0" in the output */
		vn[k] = v3_add(vn[k], v3(0, 0, 0));
	}
	printf("\n%s texfunc %s.t%ld\n4 sm_dx sm_dy sm_dz smooth.cal\n0\n17\n",
	    mat, name, id);
	printf("\t%.17g %.17g %.17g %.17g\n", w1.x, w1.y, w1.z,
	    0.0 - v3_dot(v[0], w1));
	printf("\t%.17g %.17g %.17g %.17g\n", w2.x, w2.y, w2.z,
	    0.0 - v3_dot(v[0], w2));
	for (k = 0; k < 3; k++)
		printf("\t%.12g %.12g %.12g\n", vn[k].x, vn[k].y, vn[k].z);
	printf("\n%s.t%ld polygon %s.%ld\n0\n0\n9\n", name, id, name, id);
	for (k = 0; k < 3; k++)
		printf("\t%.12g %.12g %.12g\n", v[k].x, v[k].y, v[k].z);
}

static int
psurf_main(int argc, char **argv)
{
	const char *names[3] = { "x(s,t) expression", "y(s,t) expression",
		"z(s,t) expression" };
	const char *params[2] = { "s", "t" };
	double off[3] = { 0, 0, 0 }, scale = 0;
	vec3 *pt = NULL;
	normals nm = { NULL, NULL };
	tool_gen g;
	grid gr;
	err_rec e;
	long m, n, i, j, id = 1;
	int rc, smooth = 0, nops;
	char **ops = NULL;
	tool_opt opts[TOOL_GEN_OPTS + 1];
	const tool_cmd cmd = { .prog = prog,
		.operands = "material name 'x(s,t)' 'y(s,t)' 'z(s,t)' m n",
		.about = "A parametric surface x(s,t), y(s,t), z(s,t) in the .cal "
		"language as Radiance polygons over an m by n grid of s and t in "
		"[0, 1].", .shared = opts, .lead = 7, .min_ops = 7, .max_ops = 7 };

	err_clear(&e);
	memset(&g, 0, sizeof g);
	if ((rc = tool_gen_init(&g, params, 2, &e)) != ERR_OK)
		goto fail;
	tool_gen_opts(&g, off, &smooth, "Triangles whose shading normals a "
	    "texfunc with smooth.cal interpolates.", opts);
	if ((rc = tool_parse(&cmd, argc, argv, &ops, &nops)) != 0) {
		tool_gen_free(&g);
		return rc == TOOL_DONE ? tool_close_stdout(prog) : rc;
	}
	free(ops);
	rc = tool_gen_names(argv[1], argv[2], &e);
	if (rc == ERR_OK)
		rc = parse_long(argv[6], "m", 1, MAX_GRID, &m, &e);
	if (rc == ERR_OK)
		rc = parse_long(argv[7], "n", 1, MAX_GRID, &n, &e);
	if (rc == ERR_OK)
		rc = tool_gen_finish(&g, (const char *const *)argv + 3, names, 3,
		    &e);
	if (rc != ERR_OK)
		goto fail;

	/* every point first: an error leaves no partial output */
	pt = malloc((size_t)(m + 1) * (size_t)(n + 1) * sizeof *pt);
	if (pt == NULL) {
		rc = err_set(&e, ERR_NOMEM, "out of memory for %ld x %ld cells",
		    m, n);
		goto fail;
	}
	for (i = 0; i <= m; i++)
		for (j = 0; j <= n; j++) {
			double st[2], v[3];

			st[0] = (double)i / (double)m;
			st[1] = (double)j / (double)n;
			if ((rc = tool_gen_eval(&g, st, v, &e)) != ERR_OK)
				goto fail;
			pt[i * (n + 1) + j] = v3(v[0] + off[0], v[1] + off[1],
				v[2] + off[2]);
			scale = fmax(scale, fmax(fabs(v[0]), fmax(fabs(v[1]),
				fabs(v[2]))));
		}
	gr.pt = pt;
	gr.m = m;
	gr.n = n;
	gr.eps = 1e-9 * fmax(scale, 1e-30);
	if (smooth && (rc = vertex_normals(&gr, &g, fmax(scale, 1e-30), &nm,
	    &e)) != ERR_OK)
		goto fail;

	tool_print_command(stdout, prog, argc, argv);
	for (i = 0; i < m; i++)
		for (j = 0; j < n; j++) {
			cell_poly p[2];
			int k, np = cell_polys(&gr, i, j, smooth, p);

			for (k = 0; k < np; k++) {
				vec3 v[3], nf;

				if (!smooth)
					print_poly(argv[1], argv[2], id++, &gr, &p[k]);
				else if (written_tri(&gr, &p[k], v, &nf) == 0)
					print_smooth_tri(argv[1], argv[2], id++, &gr,
						&nm, &p[k]);
			}
		}
	rc = ERR_OK;
fail:
	free(nm.n);
	free(nm.have);
	free(pt);
	tool_gen_free(&g);
	return rc == ERR_OK ? tool_close_stdout(prog) : tool_fail(prog, &e);
}

/* The expressions are evaluated in a thread with a stack that holds them. */
int
main(int argc, char **argv)
{
	return tool_run_with_cal_stack(prog, psurf_main, argc, argv);
}
