/*
 * psurf -- a parametric surface x(s,t), y(s,t), z(s,t) as Radiance
 * polygons over an m by n grid, with expressions in the .cal language
 * (the scheme of Radiance's gensurf); with -smooth, triangles whose
 * shading normals a texfunc with cal/smooth.cal interpolates.  The
 * geometry is gen/gen.h's.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/num.h"
#include "base/parse.h"
#include "gen/gen.h"
#include "tool.h"

static const char *const prog = "psurf";

#define MAX_GRID 4096L

static void
print_poly(const char *mat, const char *name, long id, const gen_grid *g,
	const gen_poly *p)
{
	int k;

	printf("\n%s polygon %s.%ld\n0\n0\n%d\n", mat, name, id, 3 * p->nv);
	for (k = 0; k < p->nv; k++) {
		vec3 v = g->pt[p->v[k]];

		printf("\t%.12g %.12g %.12g\n", v.x, v.y, v.z);
	}
}

/* A point of the surface, without the -translate offset. */
static int
surf_at(void *gen, double s, double t, vec3 *p, err_rec *e)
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

/* A triangle with its texfunc (smooth.cal): the barycentric functionals
 * get every digit, as their terms are the triangle's distance from the
 * origin over its size; then the corner normals. */
static void
print_smooth_tri(const char *mat, const char *name, long id,
	const gen_grid *g, const gen_normals *nm, const gen_poly *p)
{
	gen_tri t;
	int k;

	gen_smooth_tri(g, nm, p, &t);
	printf("\n%s texfunc %s.t%ld\n4 sm_dx sm_dy sm_dz smooth.cal\n0\n17\n",
	    mat, name, id);
	for (k = 0; k < 2; k++)
		printf("\t%.17g %.17g %.17g %.17g\n", t.w[k].x, t.w[k].y, t.w[k].z,
		    t.w0[k]);
	for (k = 0; k < 3; k++)
		printf("\t%.12g %.12g %.12g\n", t.n[k].x, t.n[k].y, t.n[k].z);
	printf("\n%s.t%ld polygon %s.%ld\n0\n0\n9\n", name, id, name, id);
	for (k = 0; k < 3; k++)
		printf("\t%.12g %.12g %.12g\n", t.v[k].x, t.v[k].y, t.v[k].z);
}

static int
psurf_main(int argc, char **argv)
{
	const char *names[3] = { "x(s,t) expression", "y(s,t) expression",
		"z(s,t) expression" };
	const char *params[2] = { "s", "t" };
	double off[3] = { 0, 0, 0 }, scale = 0;
	vec3 *pt = NULL;
	gen_normals nm = { NULL, NULL };
	char *line = NULL;
	tool_gen g;
	gen_grid gr;
	err_rec e;
	long m, n, i, j, id = 1;
	int rc, smooth = 0, done;
	tool_opt opts[TOOL_GEN_OPTS + 1];
	const tool_cmd cmd = { .prog = prog,
		.operands = "material name 'x(s,t)' 'y(s,t)' 'z(s,t)' m n",
		.about = "A parametric surface x(s,t), y(s,t), z(s,t) in the .cal "
		"language as Radiance polygons over an m by n grid of s and t in "
		"[0, 1].", .shared = opts, .lead = 7, .min_ops = 7, .max_ops = 7 };

	const tool_gen_start start = { .cmd = &cmd, .params = params,
		.nparam = 2, .off = off, .smooth = &smooth, .smooth_help =
		"Triangles whose shading normals a texfunc with smooth.cal "
		"interpolates.", .opts = opts };

	err_clear(&e);
	rc = tool_gen_begin(&g, &start, argc, argv, &done, &e);
	if (done >= 0)
		return done;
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
	gr.m = m;
	gr.n = n;
	gr.pt = pt = malloc((size_t)(m + 1) * (size_t)(n + 1) * sizeof *pt);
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
			pt[gen_grid_at(&gr, i, j)] = v3(v[0] + off[0], v[1] + off[1],
				v[2] + off[2]);
			scale = fmax(scale, fmax(fabs(v[0]), fmax(fabs(v[1]),
				fabs(v[2]))));
		}
	gr.eps = 1e-9 * fmax(scale, 1e-30);
	if (smooth && (rc = gen_vertex_normals(&gr, surf_at, &g,
	    fmax(scale, 1e-30), &nm, &e)) != ERR_OK)
		goto fail;
	if ((line = tool_command_line(prog, argc, argv)) == NULL) {
		rc = err_set(&e, ERR_NOMEM, "out of memory");
		goto fail;
	}
	printf("# %s\n", line);
	for (i = 0; i < m; i++)
		for (j = 0; j < n; j++) {
			gen_poly p[2];
			int k, np = gen_cell_polys(&gr, i, j, smooth, p);

			for (k = 0; k < np; k++) {
				vec3 v[3], nf;

				if (!smooth)
					print_poly(argv[1], argv[2], id++, &gr, &p[k]);
				else if (gen_written_tri(&gr, &p[k], v, &nf) == 0)
					print_smooth_tri(argv[1], argv[2], id++, &gr,
						&nm, &p[k]);
			}
		}
	rc = ERR_OK;
fail:
	free(line);
	gen_normals_free(&nm);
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
