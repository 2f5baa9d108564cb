/*
 * meter_flux.c -- the sample's flux through an instrument's apertures.
 *
 * The sample flux is the diffuse part -- a constant BRDF's flux is kd
 * times the two apertures' projected solid angles -- plus the lobe's, a
 * nested integral: outer over one aperture, inner over the other, both in
 * gnomonic tangent-plane coordinates.  Below, "source" and "receptor"
 * name the outer and inner apertures.  Narrow lobes are found by telling the integrator where they are.  The
 * receptor integral is split at the mirror point of the current source
 * point and at the ends of the lobe's core, and each axis is mapped there
 * by x = m + s tan(u) (meter_int.h), which turns a lobe of any width into
 * a broad bump the degree-13 rule resolves in few regions.  The source
 * integral is split and mapped the same way where the mirror point
 * crosses a receptor edge (the outer integrand steps there), and the
 * aperture with fewer such steps is integrated outside (the flux is
 * symmetric).  When the sample is symmetric about the plane of incidence
 * (an isotropic lobe, or an anisotropic one turned by a multiple of 90
 * degrees), so is the outer integrand: its map is odd about the plane,
 * each inner integral serves its mirrored point too, and on the plane
 * itself the inner integral covers half the aperture.  Horizons lie on
 * cell boundaries.  (The standard's flux, meter_mirror.c, is integrated
 * over the exact preimage of the receptor under the mirror map, never as
 * an indicator function.)
 */
#include "meter.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/num.h"
#include "meter_int.h"

/* Inner tolerances are this fraction of the outer ones; the inner error
 * estimates are folded into the outer ones, so the outer rule keeps the
 * rest (measured: 0.5 costs 30 % less than 0.1 at the same true error).
 * When the whole lobe lies inside the inner aperture for every outer point
 * (it is narrow there and no mirror-edge step reaches the outer aperture)
 * the outer integrand is nearly constant and its rule error negligible:
 * the inner integrals then take METER_INNER_FRACTION_FLAT (measured over
 * 40 widths from 1e-5 to 0.3 at 1e-6 on every instrument: no reading
 * dearer, 8 % less in all, 20 % less for the dearest D523 60 and 85 deg
 * readings; 0.9 everywhere made readings with steps up to 2.8 times
 * dearer). */
#define METER_INNER_FRACTION 0.5
#define METER_INNER_FRACTION_FLAT 0.9
/* See meter_flux_tol: how many times its share one inner integral may
 * cost. */
#define METER_INNER_SHARE 4
/* Inner axes are mapped when the lobe is narrower than this fraction of
 * the aperture half-width, and segments within METER_MAP_REACH widths of
 * its centre (lobes) or METER_STEP_REACH widths (steps of the outer
 * integrand) are mapped about it. */
#define METER_MAP_MAX_FRACTION 0.5
#define METER_MAP_REACH 40.0
#define METER_STEP_REACH 5.0
#define METER_STEP_SCALE 10.0
/* Scale of the map in lobe deviations (measured: 3 to 4 are best). */
#define METER_MAP_SCALE 3.0
/* Radial scale of the polar map of a power-law lobe, in deviations: GGX
 * falls as (1 + r^2 / 2)^-2 there, which x = sqrt(2) tan(u) turns into
 * cos^2 u (measured: 1 and 2 cost twice as much). */
#define METER_POLAR_SCALE 1.4142135623730951
/* The lobe's core ends at this many deviations: a cell boundary there
 * keeps the core's cells free of the near-zero tail (measured best). */
#define METER_MAP_CUT 6.0

static size_t
memo_hash(double ux, double uy, size_t cap)
{
	uint64_t a, b;

	memcpy(&a, &ux, sizeof a);
	memcpy(&b, &uy, sizeof b);
	a = (a ^ (b * 0x9e3779b97f4a7c15u)) * 0xbf58476d1ce4e5b9u;
	return (size_t)(a ^ (a >> 31)) & (cap - 1);
}

/* The slot holding (ux, uy), or the free one where it would go (cap > 0). */
static memo_entry *
memo_slot(memo_entry *slot, size_t cap, double ux, double uy)
{
	size_t i;

	for (i = memo_hash(ux, uy, cap); slot[i].used; i = (i + 1) & (cap - 1))
		if (slot[i].ux == ux && slot[i].uy == uy)
			break;
	return &slot[i];
}

static const memo_entry *
memo_find(const outer_memo *m, double ux, double uy)
{
	const memo_entry *s;

	if (m->cap == 0)
		return NULL;
	s = memo_slot(m->slot, m->cap, ux, uy);
	return s->used ? s : NULL;
}

/* Remember a result; silently forgets when memory runs out (the memo
 * only saves work). */
static void
memo_put(outer_memo *m, double ux, double uy, double val, double err)
{
	memo_entry *s;

	if (2 * (m->n + 1) > m->cap) {
		size_t cap = m->cap ? 2 * m->cap : 256, k;
		memo_entry *old = m->slot, *slot = calloc(cap, sizeof *slot);

		if (slot == NULL)
			return;
		for (k = 0; k < m->cap; k++)
			if (old[k].used)
				*memo_slot(slot, cap, old[k].ux, old[k].uy) = old[k];
		free(old);
		m->slot = slot;
		m->cap = cap;
	}
	s = memo_slot(m->slot, m->cap, ux, uy);
	if (!s->used)
		m->n++;
	*s = (memo_entry){ ux, uy, val, err, 1 };
}

void
meter_flux_ctx_free(flux_ctx *c)
{
	free(c->memo.slot);
	free(c);
}

/* Tensor-product cells of two maps; returns their number. */
static size_t
map_cells(const axis_map *mx, const axis_map *my, cub_rect *cells,
	cub_rect *dom)
{
	double ux[MAP_MAX_EDGES], uy[MAP_MAX_EDGES];
	int nx = axis_map_edges(mx, ux), ny = axis_map_edges(my, uy);
	long n;

	dom->lo[0] = ux[0];
	dom->hi[0] = ux[nx - 1];
	dom->lo[1] = uy[0];
	dom->hi[1] = uy[ny - 1];
	n = cub_grid(ux, (size_t)nx, uy, (size_t)ny, cells,
		MAP_MAX_EDGES * MAP_MAX_EDGES);
	return n > 0 ? (size_t)n : 0;   /* 0: cub_integrate refuses it */
}

/* Entry and exit distances (in lobe widths) of the ray from the mirror
 * point at angle phi through the inner aperture; *t_out <= *t_in when it
 * misses. */
static void
polar_ray(const flux_ctx *c, double phi, double *t_in, double *t_out)
{
	double d[2] = { c->polar_w[0] * cos(phi), c->polar_w[1] * sin(phi) };
	double lo[2] = { -c->rec.hx, c->polar_ylo }, hi[2] = { c->rec.hx, c->rec.hy };
	double a = 0.0, b = NUM_INF;
	int k;

	for (k = 0; k < 2; k++) {
		if (d[k] != 0.0) {
			double t1 = (lo[k] - c->polar_c[k]) / d[k], t2 = (hi[k] - c->polar_c[k]) / d[k];

			a = fmax(a, fmin(t1, t2));
			b = fmin(b, fmax(t1, t2));
		} else if (c->polar_c[k] < lo[k] || c->polar_c[k] > hi[k]) {
			b = -1.0;
		}
	}
	*t_in = a;
	*t_out = b;
}

/* The inner aperture's point for polar cell coordinates (rho in [0, 1]
 * across the aperture along the ray, phi its angle) and the Jacobian. */
static void
polar_point(const flux_ctx *c, double rho, double phi, double *px,
	double *py, double *jac)
{
	double t_in, t_out, u0, u1, u, t, r;

	polar_ray(c, phi, &t_in, &t_out);
	if (!(t_out > t_in)) {
		*px = c->polar_c[0];
		*py = c->polar_c[1];
		*jac = 0.0;
		return;
	}
	u0 = atan(t_in / METER_POLAR_SCALE);
	u1 = atan(t_out / METER_POLAR_SCALE);
	u = u0 + rho * (u1 - u0);
	t = tan(u);
	r = METER_POLAR_SCALE * t;
	*jac = r * c->polar_w[0] * c->polar_w[1] * METER_POLAR_SCALE * (1.0 + t * t) * (u1 - u0);
	*px = fmin(c->rec.hx, fmax(-c->rec.hx, c->polar_c[0] + r * c->polar_w[0] * cos(phi)));
	*py = fmin(c->rec.hy, fmax(c->polar_ylo, c->polar_c[1] + r * c->polar_w[1] * sin(phi)));
}

/*
 * Polar cells about the mirror point (inside the aperture or not) for a
 * lobe with power-law tails: the lobe is a function of the width-scaled
 * distance from it, made smooth by a radial tan map, where tensor maps
 * leave a non-separable peak and a ridge along the diagonal.  One sector
 * between each two of the aperture's corners, where the ray's entry or
 * exit edge changes.  Returns the number of cells.
 */
static size_t
polar_cells(flux_ctx *c, double mx, double my, const double w[2],
	cub_rect *dom)
{
	double ylo = c->inner_half ? 0.0 : -c->rec.hy, a[6], ref;
	double cx[4] = { c->rec.hx, -c->rec.hx, -c->rec.hx, c->rec.hx };
	double cy[4] = { c->rec.hy, c->rec.hy, ylo, ylo };
	int inside, na = 0, i, j;
	size_t n = 0;

	c->polar = 1;
	c->polar_c[0] = mx;
	c->polar_c[1] = c->inner_half ? 0.0 : my;
	c->polar_w[0] = w[0];
	c->polar_w[1] = w[1];
	c->polar_ylo = ylo;
	inside = fabs(mx) < c->rec.hx && c->polar_c[1] > ylo && c->polar_c[1] < c->rec.hy;
	/* corner angles, unwrapped about the direction of the aperture's
	 * centre (all within pi of it unless the point is inside) */
	ref = atan2((0.5 * (ylo + c->rec.hy) - c->polar_c[1]) / w[1], -mx / w[0]);
	for (i = 0; i < 4; i++) {
		double t = atan2((cy[i] - c->polar_c[1]) / w[1], (cx[i] - mx) / w[0]);

		while (t < ref - NUM_PI)
			t += 2.0 * NUM_PI;
		while (t > ref + NUM_PI)
			t -= 2.0 * NUM_PI;
		a[na++] = t;
	}
	for (i = 1; i < na; i++)
		for (j = i; j > 0 && a[j] < a[j - 1]; j--) {
			double t = a[j];

			a[j] = a[j - 1];
			a[j - 1] = t;
		}
	if (inside)
		a[na++] = a[0] + 2.0 * NUM_PI;
	for (i = 0; i + 1 < na; i++)
		if (a[i + 1] > a[i])
			c->cells[n++] = (cub_rect){ { 0.0, a[i] }, { 1.0, a[i + 1] } };
	dom->lo[0] = 0.0;
	dom->hi[0] = 1.0;
	dom->lo[1] = a[0];
	dom->hi[1] = a[na - 1];
	return n;
}

static int
inner_integrand(const double *x, void *vctx, unsigned fdim, double *fval,
	double *ferr)
{
	flux_ctx *c = vctx;
	double jac, cos_r, rho, dx, dy, px, py;
	vec3 r, rl;

	(void)fdim;
	(void)ferr;
	if (c->polar) {
		polar_point(c, x[0], x[1], &px, &py, &dx);
		dy = 1.0;
	} else {
		px = axis_map_x(&c->map[0], x[0], &dx);
		py = axis_map_x(&c->map[1], x[1], &dy);
	}
	r = aperture_dir(&c->rec, px, py, &jac);
	cos_r = v3_dot(r, c->frame.n);
	if (cos_r <= 0.0) {
		fval[0] = 0.0;
		return 0;
	}
	rl = to_local(&c->frame, r);
	rho = c->ks * brdf_lobe(c->b, c->s_local, rl);
	fval[0] = rho * cos_r * jac * dx * dy;
	return 0;
}

/* The lobe's deviations about the mirror point in the receptor plane,
 * across x and y, for a source point of cosine cos_s: a half-vector lobe
 * is narrower out of the plane. */
void
meter_inner_widths(const flux_ctx *c, double cos_s, double w[2])
{
	w[0] = c->width[0];
	w[1] = c->mirror_lobe ? c->width[1] : c->width[1] * fmax(cos_s, 1e-3);
}

/*
 * Receptor maps for the current source point: both axes mapped about the
 * mirror point (which may lie outside the receptor), with cells split at
 * it, at the ends of the lobe's core and at the horizon; y from 0 only
 * when the inner integral is symmetric about the plane of incidence.  A
 * narrow lobe with power-law tails gets polar cells instead, when the
 * horizon does not cross the receptor.
 */
static size_t
inner_cells(flux_ctx *c, double cos_s, cub_rect *dom)
{
	double mx, my, w[2], m[2], h[2] = { c->rec.hx, c->rec.hy };
	map_feature f;
	int k, nf = 0;
	vec3 mir = mirror_about(c->frame.n, c->s_world);

	if (c->ks != 0.0 && aperture_coords(&c->rec, mir, &mx, &my) == 0) {
		meter_inner_widths(c, cos_s, w);
		m[0] = mx;
		m[1] = my;
		nf = 1;
	}
	c->polar = 0;
	if (nf && c->power_tail && !(fabs(c->rec_horizon) < h[0]) &&
	    w[0] < METER_MAP_MAX_FRACTION * h[0] &&
	    w[1] < METER_MAP_MAX_FRACTION * h[1])
		return polar_cells(c, mx, my, w, dom);
	for (k = 0; k < 2; k++) {
		double cuts[4], lo = k == 1 && c->inner_half ? 0.0 : -h[k];
		int nc = 0;

		if (k == 0)
			cuts[nc++] = c->rec_horizon;
		if (nf && w[k] < METER_MAP_MAX_FRACTION * h[k]) {
			f.c = m[k];
			f.s = METER_MAP_SCALE * w[k];
			f.reach = METER_MAP_REACH * w[k];
			cuts[nc++] = m[k];
			cuts[nc++] = m[k] - METER_MAP_CUT * w[k];
			cuts[nc++] = m[k] + METER_MAP_CUT * w[k];
			axis_map_build(&c->map[k], lo, h[k], cuts, nc, &f, 1);
		} else {
			axis_map_build(&c->map[k], lo, h[k], cuts, nc, NULL, 0);
		}
	}
	return map_cells(&c->map[0], &c->map[1], c->cells, dom);
}

/*
 * The inner integral for the outer aperture's tangent-plane point
 * (px, py): sets the current source direction and the inner maps about
 * it and leaves the partition in c->inner.  *jac is the point's
 * solid-angle Jacobian; *cos_s <= 0 (and nothing integrated) below the
 * horizon.  Returns 0 or the outer integrand's abort code.
 */
int
meter_inner_flux(flux_ctx *c, double px, double py, double *jac, double *cos_s,
	cub_result *res)
{
	cub_rect dom;
	long left;
	int rc;

	c->s_world = aperture_dir(&c->src, px, py, jac);
	*cos_s = v3_dot(c->s_world, c->frame.n);
	if (*cos_s <= 0.0)
		return 0;
	c->s_local = to_local(&c->frame, c->s_world);
	left = c->budget - c->used;
	/* a source point on the plane of symmetry sees a symmetric lobe */
	c->inner_half = c->symmetric && c->s_world.y == 0.0;
	c->inner_opts.abs_tol = c->inner_half ? 0.5 * c->inner_abs :
		c->inner_abs;
	c->inner_opts.n_initial = inner_cells(c, *cos_s, &dom);
	c->inner_opts.initial = c->cells;
	c->inner_opts.max_evals = left < c->inner_cap ? left : c->inner_cap;
	if ((long)(c->inner_opts.n_initial + 1) * 37 > c->inner_opts.max_evals)
		return METER_ABORT_BUDGET;
	rc = cub_integrate(inner_integrand, c, &dom, &c->inner_opts, c->inner,
		res, c->e);
	if (rc != ERR_OK) {
		c->inner_rc = rc;
		return rc < 0 ? -rc : rc;
	}
	c->used += res->evals;
	if (res->status == CUB_BUDGET)
		c->budget_hit = 1;
	if (c->inner_half) {
		res->val[0] *= 2.0;
		res->err[0] *= 2.0;
	}
	return 0;
}

static int
outer_integrand(const double *x, void *vctx, unsigned fdim, double *fval,
	double *ferr)
{
	flux_ctx *c = vctx;
	double jac, cos_s, dx, dy, px, py;
	cub_result res;
	int rc;

	(void)fdim;
	if (c->symmetric) {
		const memo_entry *m = memo_find(&c->memo, x[0], fabs(x[1]));

		if (m != NULL) {
			fval[0] = m->val;
			ferr[0] = m->err;
			return 0;
		}
	}
	px = axis_map_x(&c->src_map[0], x[0], &dx);
	py = axis_map_x(&c->src_map[1], x[1], &dy);
	rc = meter_inner_flux(c, px, py, &jac, &cos_s, &res);
	if (rc != 0)
		return rc;
	/* an inner integral that ran out leaves the reading unconverged
	 * whatever follows: stop rather than spend the rest */
	if (c->budget_hit)
		return METER_ABORT_BUDGET;
	if (cos_s <= 0.0) {
		fval[0] = ferr[0] = 0.0;
	} else {
		jac *= dx * dy;
		fval[0] = cos_s * jac * res.val[0];
		ferr[0] = cos_s * jac * res.err[0];
	}
	if (c->symmetric)
		memo_put(&c->memo, x[0], fabs(x[1]), fval[0], ferr[0]);
	return 0;
}

/* Luminance of an RGB triple. */
static double
luminance(const double w[3], const double rgb[3])
{
	return w[0] * rgb[0] + w[1] * rgb[1] + w[2] * rgb[2];
}

/* Fresnel factor applied to lobes without Fresnel when asked. */
static double
fresnel_scale_of(const meter_geom *g, const brdf_inst *b, const meter_opts *o)
{
	if (!o->fresnel_scale || b->model->has_fresnel)
		return 1.0;
	return num_fresnel_dielectric(g->std_ior, cos(g->theta * NUM_DEGREE));
}


/* ---- the diffuse part ---------------------------------------------- */

typedef struct proj_ctx {
	const aperture *ap;
	vec3 n;
} proj_ctx;

static int
proj_integrand(const double *x, void *vctx, unsigned fdim, double *fval,
	double *ferr)
{
	const proj_ctx *p = vctx;
	double jac, cz;
	vec3 d = aperture_dir(p->ap, x[0], x[1], &jac);

	(void)fdim;
	(void)ferr;
	cz = v3_dot(d, p->n);
	fval[0] = cz > 0.0 ? cz * jac : 0.0;
	return 0;
}

/*
 * Projected solid angle of an aperture above the plane of normal n, the
 * horizon on a cell boundary.  A diffuse BRDF is constant, so its flux
 * factorises into kd times the two apertures' projected solid angles:
 * integrated apart from the lobe, it needs no map and no nesting.
 */
static int
projected_solid_angle(const aperture *ap, vec3 n, double rel, cub_work *w,
	double *val, double *err, long *evals, err_rec *e)
{
	proj_ctx p = { ap, n };
	double xh = aperture_horizon_x(ap, n);
	cub_rect dom = { { -ap->hx, -ap->hy }, { ap->hx, ap->hy } }, cells[2];
	cub_opts o;
	cub_result r;
	int rc;

	memset(&o, 0, sizeof o);
	o.fdim = 1;
	o.rel_tol = rel;
	o.max_evals = 1000000;
	cells[0] = cells[1] = dom;
	if (isfinite(xh) && xh > -ap->hx && xh < ap->hx) {
		cells[0].hi[0] = xh;
		cells[1].lo[0] = xh;
		o.initial = cells;
		o.n_initial = 2;
	}
	rc = cub_integrate(proj_integrand, &p, &dom, &o, w, &r, e);
	if (rc != ERR_OK)
		return rc;
	if (r.status != CUB_CONVERGED)
		return err_set(e, ERR_LIMIT, "projected solid angle did not "
			"converge");
	*val = r.val[0];
	*err = r.err[0];
	*evals = r.evals;
	return ERR_OK;
}

/*
 * The lobe's deviations along the apertures' x (in the plane of
 * incidence) and y.  A lobe less than twice as wide one way as the other
 * is mapped as round, at its larger width; an anisotropic one by the
 * widths along its axes (params[roughness] and the next, brdf.h), turned
 * by the sample's rotation: exactly swapped at 90 degrees, their
 * projections otherwise.
 */
static void
lobe_widths(const brdf_inst *b, double rotation, double w[2])
{
	const brdf_model *m = b->model;
	double wmax = m->width(b->p), ax, ay, scale, r, cr, sr;

	w[0] = w[1] = wmax;
	if (!m->anisotropic)
		return;
	ax = b->p[m->roughness];
	ay = b->p[m->roughness + 1];
	if (fmin(ax, ay) > 0.5 * fmax(ax, ay))
		return;
	scale = wmax / fmax(ax, ay);
	ax *= scale;
	ay *= scale;
	r = fmod(rotation, 180.0);
	if (r == 0.0) {
		w[0] = ax;
		w[1] = ay;
	} else if (fabs(r) == 90.0) {
		w[0] = ay;
		w[1] = ax;
	} else {
		cr = cos(r * NUM_DEGREE);
		sr = sin(r * NUM_DEGREE);
		w[0] = sqrt(ax * ax * cr * cr + ay * ay * sr * sr);
		w[1] = sqrt(ax * ax * sr * sr + ay * ay * cr * cr);
	}
}

/* Number of edges of aperture in whose mirror images fall inside
 * aperture out (where the outer integrand steps). */
static int
steps_inside(const aperture *out, const aperture *in, vec3 n)
{
	double ex[4] = { -in->hx, in->hx, 0.0, 0.0 };
	double ey[4] = { 0.0, 0.0, -in->hy, in->hy };
	int k, count = 0;

	for (k = 0; k < 4; k++) {
		double jac, x, y;
		vec3 m = mirror_about(n, aperture_dir(in, ex[k], ey[k], &jac));

		if (aperture_coords(out, m, &x, &y) != 0)
			continue;
		if (k < 2 ? fabs(x) < out->hx : fabs(y) < out->hy)
			count++;
	}
	return count;
}

/*
 * Everything the nested integral of one flux needs, into c: the
 * apertures (swapped when the receptor is the better outer one), the
 * lobe, the diffuse part, the inner tolerances and budget, and the source
 * maps (the last three only when there is a lobe).  *abs_flux grows to
 * the total's tolerance when there is a diffuse part.
 */
int
meter_flux_prepare(flux_ctx *c, const meter_geom *g, double offset,
	const brdf_inst *b, const meter_opts *o, double rel, double *abs_flux,
	meter_work *w, err_rec *e)
{
	double wt[3], rgb_s[3], ks_lum, sw, kd, ps = 0.0, pr, eps, epr;
	double frac = METER_INNER_FRACTION;
	long ev_s = 0, ev_r = 0;
	int rc, k;

	c->b = b;
	c->e = e;
	c->src = aperture_at(-g->theta, g->src);
	c->rec = aperture_at(g->theta - offset, g->rec);
	c->frame = sample_frame_of(g);
	/* the apertures lie across the plane of incidence and the tilt is
	 * in it; every lobe is even in x and in y (brdf.h) */
	c->symmetric = !b->model->asymmetric &&
	    (brdf_isotropic(b) || fmod(g->rotation, 90.0) == 0.0);
	/* The flux is symmetric in source and receptor (the models are
	 * reciprocal).  Integrate outside over the aperture that sees fewer
	 * mirror-edge steps: the source for D523 (its image fits in the
	 * receptor), the receptor for E430 (the source image overfills it). */
	if (!b->model->asymmetric &&
	    steps_inside(&c->rec, &c->src, c->frame.n) <
	    steps_inside(&c->src, &c->rec, c->frame.n)) {
		aperture t = c->src;

		c->src = c->rec;
		c->rec = t;
		c->swapped = 1;
	}
	brdf_weights(o->weighting, wt);
	kd = luminance(wt, b->colour) * (1.0 - b->spec) / NUM_PI;
	for (k = 0; k < 3; k++)
		rgb_s[k] = b->metal ? b->colour[k] : 1.0;
	ks_lum = b->model->has_lobe ? b->spec * luminance(wt, rgb_s) : 0.0;
	c->ks = ks_lum * fresnel_scale_of(g, b, o);
	lobe_widths(b, g->rotation, c->width);
	c->mirror_lobe = b->model->mirror_lobe;
	c->power_tail = b->model->power_tail;
	c->rec_horizon = aperture_horizon_x(&c->rec, c->frame.n);
	if (kd > 0.0) {
		rc = projected_solid_angle(&c->src, c->frame.n, 0.1 * rel,
		    &w->inner, &ps, &eps, &ev_s, e);
		if (rc == ERR_OK)
			rc = projected_solid_angle(&c->rec, c->frame.n, 0.1 * rel,
			    &w->inner, &pr, &epr, &ev_r, e);
		if (rc != ERR_OK)
			return rc;
		c->diffuse = kd * ps * pr;
		c->diffuse_err = kd * (ps * epr + pr * eps);
		/* the lobe need only be good to the total's tolerance */
		*abs_flux = fmax(*abs_flux, 0.5 * rel * c->diffuse);
	}
	c->diffuse_evals = ev_s + ev_r;
	if (c->ks == 0.0)
		return ERR_OK;
	c->inner = &w->inner;
	c->budget = o->max_evals - ev_s - ev_r;
	c->inner_cap = c->budget;
	c->inner_opts.fdim = 1;

	/* Source maps: the horizon, and the lines where the mirror point of
	 * the source point crosses a receptor edge -- there the outer
	 * integrand steps over the lobe's width, and the map spreads it. */
	{
		double cx[4], cy[3], h[2] = { c->src.hx, c->src.hy };
		double wp = c->width[0], wq = c->mirror_lobe ? c->width[1] :
		    c->width[1] * c->src.c.z;
		double ex[2] = { -c->rec.hx, c->rec.hx };
		double ey[2] = { -c->rec.hy, c->rec.hy };
		map_feature fx[2], fy[2];
		int nfx = 0, nfy = 0, ncx = 0, ncy = 0;

		cx[ncx++] = aperture_horizon_x(&c->src, c->frame.n);
		for (k = 0; c->ks != 0.0 && k < 2; k++) {
			double jac, sx, sy;
			vec3 r = aperture_dir(&c->rec, ex[k], 0.0, &jac);
			vec3 m = mirror_about(c->frame.n, r);

			if (wp < METER_MAP_MAX_FRACTION * h[0] &&
			    aperture_coords(&c->src, m, &sx, &sy) == 0 &&
			    fabs(sx) < h[0] + METER_STEP_REACH * wp) {
				fx[nfx++] = (map_feature){ sx,
				    METER_STEP_SCALE * wp, METER_STEP_REACH * wp };
				cx[ncx++] = sx;
			}
			r = aperture_dir(&c->rec, 0.0, ey[k], &jac);
			m = mirror_about(c->frame.n, r);
			if (wq < METER_MAP_MAX_FRACTION * h[1] &&
			    aperture_coords(&c->src, m, &sx, &sy) == 0 &&
			    fabs(sy) < h[1] + METER_STEP_REACH * wq) {
				fy[nfy++] = (map_feature){ sy,
				    METER_STEP_SCALE * wq, METER_STEP_REACH * wq };
				cy[ncy++] = sy;
			}
		}
		/* between two steps, split where their maps meet */
		if (nfx == 2)
			cx[ncx++] = 0.5 * (fx[0].c + fx[1].c);
		if (nfy == 2)
			cy[ncy++] = 0.5 * (fy[0].c + fy[1].c);
		if (nfx + nfy == 0 &&
		    c->width[0] < METER_MAP_MAX_FRACTION * c->rec.hx &&
		    c->width[1] < METER_MAP_MAX_FRACTION * c->rec.hy)
			frac = METER_INNER_FRACTION_FLAT;
		axis_map_build(&c->src_map[0], -h[0], h[0], cx, ncx, fx, nfx);
		if (c->symmetric)
			axis_map_build_odd(&c->src_map[1], h[1], cy, ncy, fy, nfy);
		else
			axis_map_build(&c->src_map[1], -h[1], h[1], cy, ncy, fy,
			    nfy);
	}
	c->inner_opts.rel_tol = frac * rel;
	/* the outer integral weighs inner values by about the source's
	 * projected solid angle */
	sw = kd > 0.0 ? ps : 4.0 * c->src.hx * c->src.hy * fmax(c->src.c.z, 1e-3);
	c->inner_abs = frac * *abs_flux / sw;
	return ERR_OK;
}

/* Flux with explicit tolerances: the workhorse of meter_flux.  trace
 * (may be NULL) receives the outer partition's description. */
int
meter_flux_tol(const meter_geom *g, double offset, const brdf_inst *b,
	const meter_opts *o, double rel, double abs_flux, meter_work *w,
	double *flux, double *err, long *evals, int *status,
	flux_trace *trace, err_rec *e)
{
	flux_ctx *c;
	cub_opts oo;
	cub_rect dom;
	cub_result res;
	size_t ncell;
	int rc;
	cub_rect cells[MAP_MAX_EDGES * MAP_MAX_EDGES];

	rc = meter_geom_check(g, fabs(offset), e);
	if (rc != ERR_OK)
		return rc;
	if (o->max_evals < 37 * 37) {   /* not even one outer region's worth */
		*flux = NUM_NAN;
		*err = NUM_INF;
		*evals = 0;
		*status = CUB_BUDGET;
		return ERR_OK;
	}
	c = calloc(1, sizeof *c);
	if (c == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	rc = meter_flux_prepare(c, g, offset, b, o, rel, &abs_flux, w, e);
	if (rc != ERR_OK) {
		meter_flux_ctx_free(c);
		return rc;
	}
	if (c->ks == 0.0) {
		*flux = c->diffuse;
		*err = c->diffuse_err;
		*evals = c->diffuse_evals;
		*status = CUB_CONVERGED;
		meter_flux_ctx_free(c);
		return ERR_OK;
	}
	ncell = map_cells(&c->src_map[0], &c->src_map[1], cells, &dom);
	/* One inner integral may take at most METER_INNER_SHARE times its
	 * share of the budget over the outer points the initial cells alone
	 * need: one that needs more leaves too little for the others, and
	 * the reading stops there on its budget instead of spending it all
	 * (a lobe turned against the maps costs a million evaluations per
	 * inner integral). */
	{
		long pts = (long)ncell * 37 / (c->symmetric ? 2 : 1);

		c->inner_cap = c->budget / (pts > METER_INNER_SHARE ?
			pts / METER_INNER_SHARE : 1);
	}

	memset(&oo, 0, sizeof oo);
	oo.fdim = 1;
	oo.rel_tol = rel;
	oo.abs_tol = abs_flux;
	oo.max_evals = o->max_evals;    /* outer points; the total is capped inside */
	oo.initial = cells;
	oo.n_initial = ncell;
	rc = cub_integrate(outer_integrand, c, &dom, &oo, &w->outer, &res, e);
	*evals = c->used + c->diffuse_evals;
	if (rc == METER_ABORT_BUDGET) {
		*flux = NUM_NAN;
		*err = NUM_INF;
		*status = CUB_BUDGET;
		rc = ERR_OK;
	} else if (rc == ERR_OK) {
		*flux = c->diffuse + res.val[0];
		*err = c->diffuse_err + res.err[0];
		*status = (res.status == CUB_BUDGET || c->budget_hit) ?
			CUB_BUDGET : CUB_CONVERGED;
		if (trace != NULL) {
			trace->outer_is_source = !c->swapped;
			trace->map[0] = c->src_map[0];
			trace->map[1] = c->src_map[1];
			trace->regions = res.regions;
		}
	} else if (c->inner_rc != 0) {
		rc = c->inner_rc;
	} else if (rc > 0) {
		rc = err_set(e, ERR_INPUT, "integration aborted (%d)", rc);
	}
	meter_flux_ctx_free(c);
	return rc;
}

int
meter_flux(const meter_geom *geom, double g, const brdf_inst *b,
	const meter_opts *o, meter_work *w, double *flux, double *err,
	long *evals, int *status, err_rec *e)
{
	meter_opts eff = *o;

	eff.max_evals = meter_budget(o);
	return meter_flux_tol(geom, g, b, &eff, o->rel_tol, 0.0, w, flux, err,
		evals, status, NULL, e);
}
