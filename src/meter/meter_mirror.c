/*
 * meter_mirror.c -- the standard's flux: a smooth dielectric mirror
 * integrated over the exact preimage of the receptor.
 */
#include "meter.h"

#include <math.h>
#include <string.h>

#include "base/num.h"
#include "meter_int.h"

/*
 * For an untilted mirror the source point (x, y) reflects to receptor
 * coordinates x' = tan(g - atan x), y' = -y / D(x), D = cos g + x sin g.
 * The preimage of the receptor is therefore x in [x1, x2] and
 * |y| <= hy_r D(x): integrate over x with y = Y(x) t, t in [-1, 1].
 */
typedef struct mirror_ctx {
	aperture src;
	double n, g, hy_r;
} mirror_ctx;

static double
mirror_halfwidth(const mirror_ctx *m, double x)
{
	double d = cos(m->g) + x * sin(m->g);

	return fmin(m->src.hy, m->hy_r * d);
}

static int
mirror_integrand(const double *x, void *vctx, unsigned fdim, double *fval,
	double *ferr)
{
	const mirror_ctx *m = vctx;
	double y_half = mirror_halfwidth(m, x[0]), jac, cs;
	vec3 s;

	(void)fdim;
	(void)ferr;
	if (y_half <= 0.0) {
		fval[0] = 0.0;
		return 0;
	}
	s = aperture_dir(&m->src, x[0], y_half * x[1], &jac);
	cs = s.z;
	fval[0] = cs > 0.0 ?
		num_fresnel_dielectric(m->n, cs) * cs * jac * y_half : 0.0;
	return 0;
}

int
meter_mirror_flux(const meter_geom *geom, double g, double n,
	const meter_opts *o, meter_work *w, double *flux, double *err,
	long *evals, err_rec *e)
{
	mirror_ctx m;
	double hx_r, x1, x2, xk, gr = g * NUM_DEGREE;
	cub_rect cells[2], dom;
	cub_opts oo;
	cub_result res;
	size_t nc = 0;
	int rc;

	rc = meter_geom_check(geom, fabs(g), e);
	if (rc != ERR_OK)
		return rc;
	m.src = aperture_at(-geom->theta, geom->src);
	m.n = n;
	m.g = gr;
	m.hy_r = tan(0.5 * geom->rec[1] * NUM_DEGREE);
	hx_r = tan(0.5 * geom->rec[0] * NUM_DEGREE);
	/* x' decreases with x: receptor edge +hx_r maps to the lower x */
	x1 = fmax(-m.src.hx, tan(gr - atan(hx_r)));
	x2 = fmin(m.src.hx, tan(gr + atan(hx_r)));
	*evals = 0;
	if (!(x2 > x1)) {
		*flux = 0.0;
		*err = 0.0;
		return ERR_OK;
	}
	/* kink where the receptor's y edge meets the source's */
	xk = fabs(sin(gr)) > 1e-15 ?
		(m.src.hy / m.hy_r - cos(gr)) / sin(gr) : NUM_NAN;
	if (isfinite(xk) && xk > x1 && xk < x2) {
		cells[0] = (cub_rect){ { x1, -1.0 }, { xk, 1.0 } };
		cells[1] = (cub_rect){ { xk, -1.0 }, { x2, 1.0 } };
		nc = 2;
	} else {
		cells[0] = (cub_rect){ { x1, -1.0 }, { x2, 1.0 } };
		nc = 1;
	}
	dom = (cub_rect){ { x1, -1.0 }, { x2, 1.0 } };
	memset(&oo, 0, sizeof oo);
	oo.fdim = 1;
	oo.rel_tol = fmin(o->rel_tol, 1e-10);
	oo.abs_tol = 0.0;
	oo.max_evals = 1000000;
	oo.initial = cells;
	oo.n_initial = nc;
	rc = cub_integrate(mirror_integrand, &m, &dom, &oo, &w->outer, &res, e);
	if (rc != ERR_OK)
		return rc;
	*flux = res.val[0];
	*err = res.err[0];
	*evals = res.evals;
	if (res.status != CUB_CONVERGED)
		return err_set(e, ERR_LIMIT, "the standard's flux did not converge");
	return ERR_OK;
}
