/*
 * revolve -- a surface of revolution about the z axis as Radiance cones,
 * cups, cylinders, tubes and rings, from a profile z(t), r(t) written in
 * the .cal language (the scheme of Radiance's genrev).  With -smooth every
 * cone, cup, cylinder and tube gets a texfunc (cal/revsmooth.cal) that
 * turns its normal smoothly into its neighbours', except across creases.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"
#include "gen/gen.h"
#include "tool.h"

static const char *const prog = "revolve";

#define MAX_SEGMENTS 1000000L

/* Primitive name.i of mat, or of its texture name.ti when tex. */
static void
print_prim(const char *mat, int tex, const char *type, const char *name,
	long i, const double *a, int n)
{
	int k;

	if (tex)
		printf("\n%s.t%ld %s %s.%ld\n0\n0\n%d\n", name, i, type, name, i,
		    n);
	else
		printf("\n%s %s %s.%ld\n0\n0\n%d\n", mat, type, name, i, n);
	for (k = 0; k < n; k++)
		printf("%s%.12g%s", k % 3 == 0 ? "\t" : " ", a[k],
		    k % 3 == 2 || k == n - 1 ? "\n" : "");
}

/* The texfunc of segment i, name.ti, which its surface then takes as
 * modifier. */
static void
print_smooth(const char *mat, const char *name, long i, const double *off,
	double z0, double z1, const gen_seg *s)
{
	printf("\n%s texfunc %s.t%ld\n4 rs_dx rs_dy rs_dz revsmooth.cal\n0\n8\n"
	    "\t%.12g %.12g\n\t%.12g %.12g\n\t%.12g %.12g\n\t%.12g %.12g\n",
	    mat, name, i, off[0], off[1], off[2] + z0, off[2] + z1,
	    s->n0[0], s->n0[1], s->n1[0], s->n1[1]);
}

static int
revolve_main(int argc, char **argv)
{
	const char *names[2] = { "z(t) expression", "r(t) expression" };
	const char *params[1] = { "t" };
	double off[3] = { 0, 0, 0 }, *z = NULL, *r = NULL, scale = 0, eps;
	gen_seg *sn = NULL;
	char *line = NULL;
	tool_gen g;
	err_rec e;
	long nseg, i;
	int rc, smooth = 0, tex, done;
	tool_opt opts[TOOL_GEN_OPTS + 1];
	const tool_cmd cmd = { .prog = prog,
		.operands = "material name 'z(t)' 'r(t)' nseg", .about = "A "
		"surface of revolution about the z axis as Radiance cones, cups, "
		"cylinders, tubes and rings, from a profile z(t), r(t) in the .cal "
		"language, t in [0, 1] in nseg steps.", .shared = opts,
		.lead = 5, .min_ops = 5, .max_ops = 5 };

	const tool_gen_start start = { .cmd = &cmd, .params = params,
		.nparam = 1, .off = off, .smooth = &smooth, .smooth_help =
		"Smoothed shading: a texfunc (revsmooth.cal) per step turns the "
		"normal into its neighbours', except across creases.",
		.opts = opts };

	err_clear(&e);
	rc = tool_gen_begin(&g, &start, argc, argv, &done, &e);
	if (done >= 0)
		return done;
	if (rc == ERR_OK)
		rc = parse_long(argv[5], "nseg", 1, MAX_SEGMENTS, &nseg, &e);
	if (rc == ERR_OK)
		rc = tool_gen_finish(&g, (const char *const *)argv + 3, names, 2,
		    &e);
	if (rc != ERR_OK)
		goto fail;

	/* every point first: an error leaves no partial output */
	z = malloc(((size_t)nseg + 1) * sizeof *z);
	r = malloc(((size_t)nseg + 1) * sizeof *r);
	if (z == NULL || r == NULL) {
		rc = err_set(&e, ERR_NOMEM, "out of memory for %ld segments", nseg);
		goto fail;
	}
	for (i = 0; i <= nseg; i++) {
		double t = (double)i / (double)nseg, v[2];

		if ((rc = tool_gen_eval(&g, &t, v, &e)) != ERR_OK)
			goto fail;
		if (v[1] < 0) {
			rc = err_set(&e, ERR_INPUT, "r(t) = %.10g is negative at "
			    "t = %.10g", v[1], t);
			goto fail;
		}
		z[i] = v[0];
		r[i] = v[1];
		scale = fmax(scale, fmax(fabs(v[0]), v[1]));
	}
	/* steps below this are rounding, not shape */
	eps = 1e-9 * fmax(scale, 1e-30);
	if (smooth) {
		if ((sn = calloc((size_t)nseg + 1, sizeof *sn)) == NULL) {
			rc = err_set(&e, ERR_NOMEM, "out of memory for %ld "
			    "segments", nseg);
			goto fail;
		}
		gen_rev_normals(z, r, nseg, eps, sn);
	}

	if ((line = tool_command_line(prog, argc, argv)) == NULL) {
		rc = err_set(&e, ERR_NOMEM, "out of memory");
		goto fail;
	}
	printf("# %s\n", line);
	for (i = 1; i <= nseg; i++) {
		double z0 = z[i - 1], z1 = z[i], r0 = r[i - 1], r1 = r[i], a[8];
		int flat_z = fabs(z1 - z0) <= eps, flat_r = fabs(r1 - r0) <= eps;

		if (r0 <= eps)
			r0 = 0;
		if (r1 <= eps)
			r1 = 0;
		if ((flat_z && flat_r) || (r0 == 0 && r1 == 0))
			continue;       /* a point, or a stretch of the axis */
		a[0] = off[0];
		a[1] = off[1];
		a[2] = off[2] + z0;
		if (flat_z) {
			/* facing +z when the profile runs toward the axis */
			a[3] = 0;
			a[4] = 0;
			a[5] = r1 < r0 ? 1 : -1;
			a[6] = fmin(r0, r1);
			a[7] = fmax(r0, r1);
			print_prim(argv[1], 0, "ring", argv[2], i, a, 8);
			continue;
		}
		a[3] = off[0];
		a[4] = off[1];
		a[5] = off[2] + z1;
		tex = smooth && sn[i].ok && gen_rev_smoothed(&sn[i]);
		if (tex)
			print_smooth(argv[1], argv[2], i, off, z0, z1, &sn[i]);
		if (flat_r) {
			a[6] = r0;
			print_prim(argv[1], tex, z1 > z0 ? "cylinder" : "tube",
			    argv[2], i, a, 7);
		} else {
			a[6] = r0;
			a[7] = r1;
			print_prim(argv[1], tex, z1 > z0 ? "cone" : "cup", argv[2],
			    i, a, 8);
		}
	}
	rc = ERR_OK;
fail:
	free(line);
	free(sn);
	free(z);
	free(r);
	tool_gen_free(&g);
	return rc == ERR_OK ? tool_close_stdout(prog) : tool_fail(prog, &e);
}

/* The expressions are evaluated in a thread with a stack that holds them. */
int
main(int argc, char **argv)
{
	return tool_run_with_cal_stack(prog, revolve_main, argc, argv);
}
