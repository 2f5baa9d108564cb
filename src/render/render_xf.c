/*
 * render_xf.c -- Radiance's transform arguments of function files
 * (-t x y z, -rx/-ry/-rz degrees, -s factor, -mx/-my/-mz, -i n), as
 * xform(1) defines them: applied in the order written, a group before
 * "-i n" once and the group after it n times.
 *
 * A transform is p -> A p + b with A = sca R, R orthogonal, so the inverse
 * is A^T / sca^2 and directions map with R (or R^T) alone.
 */
#include "render_int.h"

#include <string.h>

#include "base/parse.h"

static void
xf_identity(rt_xf *x)
{
	memset(x, 0, sizeof *x);
	x->a[0][0] = x->a[1][1] = x->a[2][2] = 1;
	x->sca = 1;
}

/* x = y after x: A = Ay Ax, b = Ay bx + by, sca multiplies. */
static void
xf_then(rt_xf *x, const rt_xf *y)
{
	rt_xf r;
	int i, j, k;

	for (i = 0; i < 3; i++) {
		for (j = 0; j < 3; j++) {
			r.a[i][j] = 0;
			for (k = 0; k < 3; k++)
				r.a[i][j] += y->a[i][k] * x->a[k][j];
		}
		r.b[i] = y->b[i];
		for (k = 0; k < 3; k++)
			r.b[i] += y->a[i][k] * x->b[k];
	}
	r.sca = x->sca * y->sca;
	*x = r;
}

static int
xf_number(int argc, char **argv, int i, const char *opt, double *v,
	err_rec *e)
{
	if (i >= argc)
		return err_set(e, ERR_INPUT, "transform: %s needs a number", opt);
	return parse_real(argv[i], opt, -1e30, 1e30, v, e);
}

int
rt_xf_parse(rt_xf *x, int argc, char **argv, err_rec *e)
{
	rt_xf group, op;
	long count = 1;
	int i, k, rc;

	xf_identity(x);
	xf_identity(&group);
	for (i = 0; i < argc; i++) {
		const char *a = argv[i];
		double v[3];

		xf_identity(&op);
		if (strcmp(a, "-t") == 0) {
			for (k = 0; k < 3; k++)
				if ((rc = xf_number(argc, argv, ++i, a, &v[k], e)) !=
				    ERR_OK)
					return rc;
			op.b[0] = v[0];
			op.b[1] = v[1];
			op.b[2] = v[2];
		} else if (a[0] == '-' && a[1] == 'r' && a[2] >= 'x' &&
		    a[2] <= 'z' && a[3] == '\0') {
			int ax = a[2] - 'x', p = (ax + 1) % 3, q = (ax + 2) % 3;
			double c, s;

			if ((rc = xf_number(argc, argv, ++i, a, &v[0], e)) != ERR_OK)
				return rc;
			c = cos(v[0] * NUM_DEGREE);
			s = sin(v[0] * NUM_DEGREE);
			/* right-handed about the axis: p toward q */
			op.a[p][p] = op.a[q][q] = c;
			op.a[q][p] = s;
			op.a[p][q] = -s;
		} else if (strcmp(a, "-s") == 0) {
			if ((rc = xf_number(argc, argv, ++i, a, &v[0], e)) != ERR_OK)
				return rc;
			if (!(v[0] > 0 || v[0] < 0))
				return err_set(e, ERR_INPUT, "transform: -s 0");
			for (k = 0; k < 3; k++)
				op.a[k][k] = v[0];
			op.sca = fabs(v[0]);
		} else if (a[0] == '-' && a[1] == 'm' && a[2] >= 'x' &&
		    a[2] <= 'z' && a[3] == '\0') {
			op.a[a[2] - 'x'][a[2] - 'x'] = -1;
		} else if (strcmp(a, "-i") == 0) {
			long n;

			if (++i >= argc)
				return err_set(e, ERR_INPUT, "transform: -i needs a "
					"count");
			if ((rc = parse_long(argv[i], "-i", 0, 1000000, &n, e)) !=
			    ERR_OK)
				return rc;
			while (count-- > 0)
				xf_then(x, &group);
			xf_identity(&group);
			count = n;
			continue;
		} else {
			return err_set(e, ERR_INPUT, "transform: unknown argument "
				"'%s'", a);
		}
		xf_then(&group, &op);
	}
	while (count-- > 0)
		xf_then(x, &group);
	return ERR_OK;
}

/* R d, or R^T d when back (R = A / sca). */
static vec3
xf_rotate(const rt_xf *x, vec3 d, int back)
{
	double in[3] = { d.x, d.y, d.z }, out[3];
	int i, k;

	for (i = 0; i < 3; i++) {
		out[i] = 0;
		for (k = 0; k < 3; k++)
			out[i] += (back ? x->a[k][i] : x->a[i][k]) * in[k];
		out[i] /= x->sca;
	}
	return v3(out[0], out[1], out[2]);
}

vec3
rt_xf_dir(const rt_xf *x, vec3 d)
{
	return xf_rotate(x, d, 0);
}

vec3
rt_xf_inv_dir(const rt_xf *x, vec3 d)
{
	return xf_rotate(x, d, 1);
}

vec3
rt_xf_inv_point(const rt_xf *x, vec3 p)
{
	vec3 q = v3(p.x - x->b[0], p.y - x->b[1], p.z - x->b[2]);

	return v3_scale(rt_xf_inv_dir(x, q), 1 / x->sca);
}
