/*
 * fit.c -- solving material parameters for target readings (see fit.h).
 *
 * A level is one free quantity with its target; level L's readings are
 * taken after the levels below it are solved (so level 0 is solved inside
 * every evaluation of level 1).  Each level works in u, the quantity's
 * natural scale: log(value) for log-scale parameters, the value itself
 * otherwise.
 */
#include "fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/root.h"

/* Lobe widths (radians) of the default search range: at 3e-5 every
 * instrument reads the smooth limit (DOI included); 1.5 is a lobe wider
 * than the hemisphere. */
#define FIT_WIDTH_MIN 3e-5
#define FIT_WIDTH_MAX 1.5
#define FIT_MAX_POINTS 160
/* Bisection steps that locate an edge of the feasible range. */
#define FIT_EDGE_STEPS 6
/* Final readings are integrated to this fraction of tol... */
#define FIT_FINAL_FRACTION 0.1
/* ...and accepted within this fraction of tol of the target. */
#define FIT_ACCEPT_FRACTION 0.5
/* Two readings differ beyond noise when they differ by more than this
 * many times the sum of their error estimates. */
#define FIT_NOISE_FACTOR 2.0
/* Step of the finite differences for the uncertainties: in u for log
 * scales (1 %), as a fraction of the range for linear ones. */
#define FIT_DIFF_STEP 0.01
/* A solution is refused when a reading good to tol leaves the quantity
 * uncertain by more than a factor e (log scales) or a fifth of its range
 * (linear ones): the reading does not determine it. */
#define FIT_MAX_LOG_UNCERT 1.0
#define FIT_MAX_LIN_UNCERT 0.2
/* Brent's x tolerance in u. */
#define FIT_U_TOL 1e-10
/* A log-scale scan never has fewer points than this. */
#define FIT_MIN_SCAN 5
/* Times a bracket may be widened when a final reading moved a crossing. */
#define FIT_MAX_WIDEN 2

/* A coarse reading, the first look at a scan point, is good to this
 * fraction of its target (or to the scan tolerance, when looser): enough
 * to tell on which side of the target a reading far from it lies. */
#define FIT_COARSE_FRACTION 0.05
/* The scan leaves out the lobes between two of its readings, both finer
 * than the instrument's geometry, that lie on one side of the target with
 * their noise below this fraction of their distance from it: as such a
 * lobe narrows it only gathers or sheds its faint tails, so the readings
 * between lie between those two. */
#define FIT_FLAT_MARGIN 0.5
/* A specularity whose lobe reading is taken no looser than at this. */
#define FIT_MIN_SPEC_HINT 1e-3
/* Loose Brent iterations before the final readings. */
#define FIT_WARM_ITER 12

/* Abort codes of the Brent callback. */
#define FIT_ABORT_NONMONO 1
#define FIT_ABORT_UNDEFINED 2
/* The warm start found no final answer: solve from the scan's bracket. */
#define FIT_WARM_MISSED (-100)

/* Readings per point: coarse (the scan's first look), scan, final. */
enum { STAGE_SCAN = 0, STAGE_FINAL = 1, STAGE_COARSE = 2, NSTAGES = 3 };

void
fit_opts_init(fit_opts *o)
{
	int k;

	memset(o, 0, sizeof *o);
	meter_opts_init(&o->meter);
	o->tol = 0.01;
	o->scan_tol = 0.05;
	o->per_decade = 4.0;
	o->linear_points = 5;
	for (k = 0; k < FIT_MAX_FREE; k++)
		o->lo[k] = o->hi[k] = NUM_NAN;
	o->max_iter = 60;
}

const char *
fit_quantity_name(const brdf_model *m, int which)
{
	return which == FIT_SPEC ? "spec" : m->params[which].name;
}

int
fit_quantity_find(const brdf_model *m, const char *name, int *which,
	err_rec *e)
{
	int k;

	if (strcmp(name, "spec") == 0) {
		if (!m->has_lobe)
			return err_set(e, ERR_INPUT, "%s has no specular lobe: its "
				"specularity is 0", m->name);
		if (m->whole_param > 0)
			return err_set(e, ERR_INPUT, "%s is the whole BRDF: its "
				"specularity is 1 (fit a parameter of its own)", m->name);
		*which = FIT_SPEC;
		return ERR_OK;
	}
	if (strcmp(name, "rough") == 0) {
		if (m->roughness < 0)
			return err_set(e, ERR_INPUT, "model '%s' has no roughness "
				"parameter", m->name);
		*which = m->roughness;
		return ERR_OK;
	}
	k = brdf_param_index(m, name);
	if (k < 0)
		return err_set(e, ERR_INPUT, "model '%s' has no parameter '%s'",
			m->name, name);
	*which = k;
	return ERR_OK;
}

double
fit_get(const brdf_inst *b, int which)
{
	return which == FIT_SPEC ? b->spec : b->p[which];
}

int
fit_set(brdf_inst *b, int which, double value, err_rec *e)
{
	if (which == FIT_SPEC)
		b->spec = value;
	else
		brdf_inst_set(b, which, value);
	return brdf_inst_finish(b, e);
}

static int
is_log(const brdf_model *m, int which)
{
	return which != FIT_SPEC && m->params[which].log_scale;
}

/* ---- default ranges ----------------------------------------------------- */

typedef struct width_ctx {
	brdf_inst b;
	int which;
	double target;
} width_ctx;

static int
width_at(const width_ctx *c, double p, double *w)
{
	brdf_inst b = c->b;
	err_rec e;

	if (fit_set(&b, c->which, p, &e) != ERR_OK)
		return ERR_INPUT;
	*w = b.model->width(b.p);
	return ERR_OK;
}

/* log(width / target) at p = exp(u) */
static int
width_gap(double u, void *vctx, double *fx)
{
	width_ctx *c = vctx;
	double w;

	if (width_at(c, exp(u), &w) != ERR_OK || !(w > 0.0))
		return 1;
	*fx = log(w / c->target);
	return 0;
}

/* The parameter value in [lo, hi] at which the width is target, or NaN
 * when the width does not pass through it there. */
static double
width_solve(width_ctx *c, double lo, double hi, double target)
{
	root_opts ro;
	root_result rr;
	err_rec e;

	c->target = target;
	root_opts_init(&ro);
	ro.x_abs = 1e-9;
	ro.x_rel = 0.0;
	if (root_brent(width_gap, c, log(lo), log(hi), &ro, &rr, &e) != ERR_OK)
		return NUM_NAN;
	return exp(rr.x);
}

int
fit_default_range(const brdf_inst *b, int which, double *lo, double *hi,
	err_rec *e)
{
	const brdf_model *m = b->model;
	const brdf_param *q;
	width_ctx c;
	double p_narrow, p_wide;

	if (which == FIT_SPEC) {
		*lo = 0.0;
		*hi = 1.0;
		return ERR_OK;
	}
	if (which < 0 || which >= m->nparams)
		return err_set(e, ERR_INPUT, "model '%s' has no parameter %d",
			m->name, which);
	q = &m->params[which];
	*lo = q->lo;
	*hi = q->hi;
	if (!q->log_scale)
		return ERR_OK;
	if (*lo <= 0.0)
		*lo = *hi * 1e-12;
	c.b = *b;
	c.which = which;
	/* widths are monotone in the shape parameters of every model here */
	p_narrow = width_solve(&c, *lo, *hi, FIT_WIDTH_MIN);
	p_wide = width_solve(&c, *lo, *hi, FIT_WIDTH_MAX);
	if (m->roughness_up >= 0 || which != m->roughness) {
		if (isfinite(p_narrow))
			*lo = p_narrow;
		if (isfinite(p_wide))
			*hi = p_wide;
	} else {
		if (isfinite(p_wide))
			*lo = p_wide;
		if (isfinite(p_narrow))
			*hi = p_narrow;
	}
	if (!(*lo < *hi))
		return err_set(e, ERR_INPUT, "%s: no useful range of %s", m->name,
			q->name);
	return ERR_OK;
}

/* ---- the solver ---------------------------------------------------------- */

typedef struct fit_point {
	double u;
	int valid;
	int stage;              /* of r */
	meter_reading r;
	meter_reading low;      /* the level below's reading, when solved */
	brdf_inst mat;          /* with the lower levels solved */
} fit_point;

typedef struct fitter {
	const fit_opts *o;
	const fit_target *t;
	int n;
	int which[FIT_MAX_FREE];
	int log[FIT_MAX_FREE];
	double u_lo[FIT_MAX_FREE], u_hi[FIT_MAX_FREE];
	double v_lo[FIT_MAX_FREE], v_hi[FIT_MAX_FREE];
	meter_opts stage_opts[FIT_MAX_FREE][NSTAGES];
	double accept[FIT_MAX_FREE][NSTAGES];   /* Brent's f tolerance */
	int affine[FIT_MAX_FREE];       /* the specularity, solved directly */
	int narrow[FIT_MAX_FREE];       /* the end of the range with the
	                                   narrower lobe: -1 lo, 1 hi, 0 none */
	double spec_hint[FIT_MAX_FREE]; /* the last solved specularity */
	meter_reading diffuse[FIT_MAX_FREE][NSTAGES];   /* at s = 0 */
	int have_diffuse[FIT_MAX_FREE][NSTAGES];
	double slope[FIT_MAX_FREE];     /* dR/du at the top level's solution
	                                   from its own readings, or NaN */
	meter_work w;
	long evals, readings;
	/* per level: why the first refused inner solve of its current scan
	 * was refused */
	err_rec inner_err[FIT_MAX_FREE];
	int have_inner_err[FIT_MAX_FREE];
} fitter;

static double
value_of(const fitter *f, int L, double u)
{
	double v = f->log[L] ? exp(u) : u;

	/* rounding must not push exp(log(lo)) outside the range */
	return num_clamp(v, f->v_lo[L], f->v_hi[L]);
}

static const char *
qname(const fitter *f, const brdf_inst *b, int L)
{
	return f->which[L] == FIT_SPEC ? "specularity" :
		fit_quantity_name(b->model, f->which[L]);
}

static int
read_with(fitter *f, int L, const brdf_inst *b, const meter_opts *mo,
	meter_reading *r, err_rec *e)
{
	const fit_target *t = &f->t[L];
	int rc;

	rc = meter_read(t->ins, NULL, b, mo, &f->w, r, e);
	if (rc != ERR_OK)
		return rc;
	f->evals += r->evals;
	f->readings++;
	if (r->status == METER_UNDEFINED)
		return err_set(e, ERR_INPUT, "%s: %s", t->ins->id, r->note);
	if (r->status != CUB_CONVERGED || !isfinite(r->value))
		return err_set(e, ERR_LIMIT, "%s: a reading did not converge "
			"within %ld model evaluations", t->ins->id,
			meter_budget(mo));
	return ERR_OK;
}

static int
take_reading(fitter *f, int L, const brdf_inst *b, int stage,
	meter_reading *r, err_rec *e)
{
	return read_with(f, L, b, &f->stage_opts[L][stage], r, e);
}

typedef struct level_sol {
	fit_point p;
} level_sol;

static int solve_level(fitter *f, int L, const brdf_inst *base, int stage,
	level_sol *sol, err_rec *e);

/* Reading of level L at u, the levels below solved first; an inner
 * refusal leaves the point invalid (outside the feasible range). */
static int
eval_point(fitter *f, int L, const brdf_inst *base, double u, int stage,
	fit_point *pt, err_rec *e)
{
	int rc;

	memset(pt, 0, sizeof *pt);
	pt->u = u;
	pt->stage = stage;
	pt->mat = *base;
	if ((rc = fit_set(&pt->mat, f->which[L], value_of(f, L, u), e)) != ERR_OK)
		return rc;
	if (L > 0) {
		level_sol s;
		err_rec ie;

		err_clear(&ie);
		rc = solve_level(f, L - 1, &pt->mat, stage, &s, &ie);
		if (rc == ERR_INPUT) {
			if (!f->have_inner_err[L])
				f->inner_err[L] = ie;
			f->have_inner_err[L] = 1;
			return ERR_OK;
		}
		if (rc != ERR_OK) {
			*e = ie;
			return rc;
		}
		pt->mat = s.p.mat;
		pt->low = s.p.r;
	}
	if ((rc = take_reading(f, L, &pt->mat, stage, &pt->r, e)) != ERR_OK)
		return rc;
	pt->valid = 1;
	return ERR_OK;
}

static double
noise(const fit_point *a, const fit_point *b)
{
	return FIT_NOISE_FACTOR * (a->r.err + b->r.err);
}

/* +1 rising, -1 falling, 0 flat within noise. */
static int
step_dir(const fit_point *a, const fit_point *b)
{
	double d = b->r.value - a->r.value;

	return d > noise(a, b) ? 1 : d < -noise(a, b) ? -1 : 0;
}

static int
above(const fit_point *p, double t)
{
	return p->r.value >= t;
}

static int
insert_point(fit_point *pts, int *np, const fit_point *p)
{
	int i;

	if (*np >= FIT_MAX_POINTS)
		return -1;
	for (i = *np; i > 0 && pts[i - 1].u > p->u; i--)
		pts[i] = pts[i - 1];
	pts[i] = *p;
	(*np)++;
	return i;
}

/* Which end of level L's range has the narrower lobe, whose readings
 * cost most and are flat where the lobe reads as a mirror: compared by
 * the model's width at the two ends.  *end: -1 lo, 1 hi, 0 neither (the
 * specularity, linear parameters, the exhaustive scan). */
static void
narrow_end(const fitter *f, int L, const brdf_inst *start, int *end)
{
	brdf_inst a = *start, b = *start;
	err_rec e;
	double wa, wb;

	*end = 0;
	/* a haze index is a difference of gloss readings at two angles,
	 * which need not be monotone where each is; a tilt moves the
	 * source's image off the centre of the receptor */
	if (f->o->exhaustive || !f->log[L] ||
	    f->t[L].ins->kind == METER_HAZE_INDEX ||
	    f->t[L].ins->geom.tilt != 0.0 ||
	    fit_set(&a, f->which[L], f->v_lo[L], &e) != ERR_OK ||
	    fit_set(&b, f->which[L], f->v_hi[L], &e) != ERR_OK)
		return;
	wa = a.model->width(a.p);
	wb = b.model->width(b.p);
	*end = wa < wb ? -1 : wb < wa ? 1 : 0;
}

/* ---- the specularity, solved directly ------------------------------------ */

/*
 * Gloss and haze readings are affine in the specularity s:
 *     R(s) = D + s (L - D)
 * with D the reading at s = 0 (the diffuse part alone, the same for the
 * whole fit) and L at s = 1 (the lobe alone, colourless for plastic), so
 * the s that meets a target is (t - D) / (L - D), with no search.  R(s)
 * is good to (1 - s) err(D) + s err(L): L is read to tol / s at the last
 * solution's s, and again when the new s needs it tighter.
 */
static int
diffuse_reading(fitter *f, int L, const brdf_inst *base, int stage,
	meter_reading *r, err_rec *e)
{
	int rc;

	if (!f->have_diffuse[L][stage]) {
		brdf_inst d = *base;

		if ((rc = fit_set(&d, FIT_SPEC, 0.0, e)) != ERR_OK ||
		    (rc = take_reading(f, L, &d, stage, &f->diffuse[L][stage],
		    e)) != ERR_OK)
			return rc;
		f->have_diffuse[L][stage] = 1;
	}
	*r = f->diffuse[L][stage];
	return ERR_OK;
}

static void held(const fitter *f, int L, const brdf_inst *b, char *buf,
	size_t cap);

static int
solve_spec(fitter *f, int L, const brdf_inst *base, int stage,
	level_sol *sol, err_rec *e)
{
	const fit_target *t = &f->t[L];
	const meter_opts *so = &f->stage_opts[L][stage];
	meter_reading d, l;
	brdf_inst lobe = *base;
	double hint = f->spec_hint[L], slope = 0.0, s = 0.0, err = 0.0;
	double r_lo, r_hi;
	char fixed[160];
	int rc, k;

	if ((rc = diffuse_reading(f, L, base, stage, &d, e)) != ERR_OK ||
	    (rc = fit_set(&lobe, FIT_SPEC, 1.0, e)) != ERR_OK)
		return rc;
	for (k = 0; k < 2; k++) {
		meter_opts mo = *so;

		mo.abs_tol = so->abs_tol / fmax(hint, FIT_MIN_SPEC_HINT);
		if ((rc = read_with(f, L, &lobe, &mo, &l, e)) != ERR_OK)
			return rc;
		slope = l.value - d.value;
		s = slope != 0.0 ? (t->value - d.value) / slope : NUM_NAN;
		err = (1.0 - s) * d.err + s * l.err;
		if (!(s > hint) || err <= so->abs_tol)
			break;
		hint = s;
	}
	held(f, L, base, fixed, sizeof fixed);
	r_lo = d.value + f->v_lo[L] * slope;
	r_hi = d.value + f->v_hi[L] * slope;
	if (!(fabs(slope) > FIT_NOISE_FACTOR * (l.err + d.err)))
		return err_set(e, ERR_INPUT, "%s %g lies where the reading does "
			"not change with the specularity beyond its error for %s%s: "
			"specularity from %.4g to %.4g reads %.4g to %.4g",
			t->ins->title, t->value, base->model->name, fixed,
			f->v_lo[L], f->v_hi[L], r_lo, r_hi);
	if (!(s >= f->v_lo[L] && s <= f->v_hi[L]))
		return err_set(e, ERR_INPUT, "%s %g is out of reach for %s%s: "
			"specularity from %.4g to %.4g reads %.4g to %.4g",
			t->ins->title, t->value, base->model->name, fixed,
			f->v_lo[L], f->v_hi[L], fmin(r_lo, r_hi), fmax(r_lo, r_hi));
	f->spec_hint[L] = s;
	memset(&sol->p, 0, sizeof sol->p);
	sol->p.u = s;
	sol->p.valid = 1;
	sol->p.stage = stage;
	sol->p.mat = *base;
	if ((rc = fit_set(&sol->p.mat, FIT_SPEC, s, e)) != ERR_OK)
		return rc;
	sol->p.r = l;
	sol->p.r.value = d.value + s * slope;
	sol->p.r.err = err;
	sol->p.r.evals = d.evals + l.evals;
	if (L == f->n - 1)
		f->slope[L] = slope;
	return ERR_OK;
}

/* ---- the scan ------------------------------------------------------------ */

/* Far enough from the target, beyond its noise, to tell its side. */
static int
decisive(const fitter *f, int L, const fit_point *p)
{
	return fabs(p->r.value - f->t[L].value) >
		FIT_NOISE_FACTOR * p->r.err + f->accept[L][STAGE_SCAN];
}

/* The finest angle of an instrument's geometry (radians): the margin
 * between the source's mirror image and the receptor's edges (half the
 * difference of their widths), and the gap between the side receptors'
 * offset and the apertures.  A lobe narrower than this puts its light
 * where a mirror does but for its faint tails. */
static double
finest_angle(const meter_instrument *ins)
{
	const meter_geom *g = &ins->geom;
	double a = NUM_INF;
	int k;

	for (k = 0; k < 2; k++)
		a = fmin(a, 0.5 * fabs(g->src[k] - g->rec[k]));
	if (ins->offset > 0.0)
		a = fmin(a, fabs(ins->offset - 0.5 * (g->src[0] + g->rec[0])));
	return a * NUM_DEGREE;
}

/* Readings p and q of lobes finer than the instrument's geometry lie on
 * one side of the target, far from it beside their noise. */
static int
beyond_fine(const fitter *f, int L, const fit_point *p, const fit_point *q)
{
	double t = f->t[L].value, spread = noise(p, q) + f->accept[L][STAGE_SCAN];
	double fine = finest_angle(f->t[L].ins);

	return p->valid && q->valid && decisive(f, L, p) && decisive(f, L, q) &&
		p->mat.model->width(p->mat.p) <= fine &&
		q->mat.model->width(q->mat.p) <= fine &&
		above(p, t) == above(q, t) &&
		spread <= FIT_FLAT_MARGIN * fmin(fabs(p->r.value - t),
		fabs(q->r.value - t));
}

static double
grid_u(const fitter *f, int L, int i, int np)
{
	/* computed, not accumulated: the last point is exactly u_hi */
	return i == np - 1 ? f->u_hi[L] : f->u_lo[L] +
		(f->u_hi[L] - f->u_lo[L]) * (double)i / (double)(np - 1);
}

/* A scan point: coarse first, again at the scan tolerance where the
 * coarse reading does not tell the side of the target. */
static int
scan_point(fitter *f, int L, const brdf_inst *base, double u, fit_point *p,
	err_rec *e)
{
	int stage = f->o->exhaustive ? STAGE_SCAN : STAGE_COARSE;
	int rc = eval_point(f, L, base, u, stage, p, e);

	if (rc == ERR_OK && p->valid && stage != STAGE_SCAN && !decisive(f, L, p))
		rc = eval_point(f, L, base, u, STAGE_SCAN, p, e);
	return rc;
}

/*
 * Readings at np grid points into pts, from the wide end toward the
 * narrow one (scan_point).  Once a lobe is finer than the instrument's
 * geometry, the reading at the narrow end is taken too; where the two lie
 * on one side of the target (beyond_fine), the readings between lie
 * between them -- a narrowing lobe finer than the apertures only gathers
 * or sheds its faint tails -- and are not taken (*np shrinks).
 */
static int
scan(fitter *f, int L, const brdf_inst *base, fit_point *pts, int *np,
	err_rec *e)
{
	int n = *np, step = f->narrow[L] < 0 ? -1 : 1;
	int first = step > 0 ? 0 : n - 1, end = step > 0 ? n - 1 : 0;
	int k, j, rc, have_end = 0;
	fit_point endp;

	for (k = 0; k < n; k++) {
		int i = first + step * k;
		fit_point *p = &pts[i];

		if (i == end && have_end) {
			*p = endp;
			continue;
		}
		if ((rc = scan_point(f, L, base, grid_u(f, L, i, n), p, e)) != ERR_OK)
			return rc;
		if (f->narrow[L] == 0 || k + 2 >= n || !p->valid ||
		    !decisive(f, L, p) || !(p->mat.model->width(p->mat.p) <=
		    finest_angle(f->t[L].ins)))
			continue;
		if (!have_end) {
			rc = scan_point(f, L, base, grid_u(f, L, end, n), &endp, e);
			if (rc != ERR_OK)
				return rc;
			have_end = 1;
		}
		if (!beyond_fine(f, L, p, &endp))
			continue;
		/* keep the points read and the end, in order */
		if (step > 0) {
			pts[k + 1] = endp;
		} else {
			for (j = 0; j <= k; j++)
				pts[1 + j] = pts[n - 1 - k + j];
			pts[0] = endp;
		}
		*np = k + 2;
		return ERR_OK;
	}
	return ERR_OK;
}

/* Bisect every edge between a valid and an invalid scan point. */
static int
refine_edges(fitter *f, int L, const brdf_inst *base, fit_point *pts,
	int *np, err_rec *e)
{
	int i, k, rc, n0 = *np;
	double edges[2 * FIT_MAX_POINTS][2];
	int ne = 0;

	for (i = 0; i + 1 < n0; i++)
		if (pts[i].valid != pts[i + 1].valid) {
			edges[ne][0] = pts[i].valid ? pts[i].u : pts[i + 1].u;
			edges[ne][1] = pts[i].valid ? pts[i + 1].u : pts[i].u;
			ne++;
		}
	for (k = 0; k < ne; k++) {
		double good = edges[k][0], bad = edges[k][1];
		int s;

		for (s = 0; s < FIT_EDGE_STEPS; s++) {
			fit_point p;
			double mid = 0.5 * (good + bad);

			rc = eval_point(f, L, base, mid, STAGE_SCAN, &p, e);
			if (rc != ERR_OK)
				return rc;
			if (insert_point(pts, np, &p) < 0)
				return err_set(e, ERR_LIMIT, "too many scan points");
			if (p.valid)
				good = mid;
			else
				bad = mid;
		}
	}
	return ERR_OK;
}

typedef struct scan_summary {
	int nvalid, ncross, cross[FIT_MAX_POINTS], run_of[FIT_MAX_POINTS];
	int nruns_crossed;
	int imin, imax;         /* valid points with the least and most reading */
	int ifirst, ilast;      /* first and last valid points */
} scan_summary;

/*
 * Steps between neighbouring valid points, grouped into monotone runs (a
 * run ends where the direction reverses beyond noise, or at an invalid
 * point), and the steps that cross the target.
 */
static void
summarise(const fit_point *pts, int np, double t, scan_summary *s)
{
	int i, run = 0, dir = 0, last_run = -1;

	memset(s, 0, sizeof *s);
	s->imin = s->imax = s->ifirst = s->ilast = -1;
	for (i = 0; i < np; i++) {
		if (!pts[i].valid)
			continue;
		s->nvalid++;
		if (s->ifirst < 0)
			s->ifirst = i;
		s->ilast = i;
		if (s->imin < 0 || pts[i].r.value < pts[s->imin].r.value)
			s->imin = i;
		if (s->imax < 0 || pts[i].r.value > pts[s->imax].r.value)
			s->imax = i;
	}
	for (i = 0; i + 1 < np; i++) {
		int d;

		if (!pts[i].valid || !pts[i + 1].valid) {
			run++;
			dir = 0;
			continue;
		}
		d = step_dir(&pts[i], &pts[i + 1]);
		if (d != 0 && dir != 0 && d != dir) {
			run++;
			dir = d;
		} else if (d != 0) {
			dir = d;
		}
		if (above(&pts[i], t) != above(&pts[i + 1], t)) {
			s->cross[s->ncross] = i;
			s->run_of[s->ncross] = run;
			if (run != last_run)
				s->nruns_crossed++;
			last_run = run;
			s->ncross++;
		}
	}
}

/* "alpha_x from 1e-05 to 1 reads 0.64 to 102.4": the scanned range. */
static void
describe_range(const fitter *f, int L, const brdf_inst *b,
	const fit_point *pts, const scan_summary *s, char *buf, size_t cap)
{
	snprintf(buf, cap, "%s from %.4g to %.4g reads %.4g to %.4g",
		qname(f, b, L), value_of(f, L, pts[s->ifirst].u),
		value_of(f, L, pts[s->ilast].u), pts[s->imin].r.value,
		pts[s->imax].r.value);
}

/* What the fixed specularity would have to be (readings affine in s). */
static int
spec_hint(fitter *f, int L, const fit_point *pts, const scan_summary *s,
	char *buf, size_t cap, err_rec *e)
{
	const fit_target *t = &f->t[L];
	int high = t->value > pts[s->imax].r.value;
	const fit_point *p = &pts[high ? s->imax : s->imin];
	brdf_inst d = p->mat;
	meter_reading rd;
	double spec = p->mat.spec, lobe, need;
	int rc;

	buf[0] = '\0';
	if (f->n != 1 || f->which[0] == FIT_SPEC || t->ins->kind == METER_DOI ||
	    !(spec > 0.0))
		return ERR_OK;
	d.spec = 0.0;
	if ((rc = take_reading(f, L, &d, STAGE_SCAN, &rd, e)) != ERR_OK)
		return rc;
	/* R(s) = D + s (L - D) at the extreme point: D the diffuse part's
	 * reading, L the lobe's per unit specularity */
	lobe = (p->r.value - (1.0 - spec) * rd.value) / spec;
	if (!(fabs(lobe - rd.value) > 0.0))
		return ERR_OK;
	need = (t->value - rd.value) / (lobe - rd.value);
	if (need >= 0.0 && need <= 1.0 && fabs(need - spec) > 1e-3 * spec)
		snprintf(buf, cap, "needs specularity %s %.3g", need > spec ?
			">=" : "<=", need);
	else if (need < 0.0 || need > 1.0)
		snprintf(buf, cap, "is out of reach with any specularity (at %s "
			"%.4g specularity 0 reads %.4g, 1 reads %.4g)",
			qname(f, &p->mat, L), value_of(f, L, p->u), rd.value, lobe);
	return ERR_OK;
}

/* The part of a message that says what was held fixed. */
static void
held(const fitter *f, int L, const brdf_inst *b, char *buf, size_t cap)
{
	buf[0] = '\0';
	if (L > 0)
		snprintf(buf, cap, " with %s held at %g", f->t[L - 1].ins->title,
			f->t[L - 1].value);
	else if (f->which[0] != FIT_SPEC && b->model->has_lobe)
		snprintf(buf, cap, " with specularity %g", b->spec);
}

static int
refuse_unreachable(fitter *f, int L, const brdf_inst *base,
	const fit_point *pts, const scan_summary *s, err_rec *e)
{
	const fit_target *t = &f->t[L];
	char range[256], hint[128], fixed[160];
	int rc;

	describe_range(f, L, base, pts, s, range, sizeof range);
	held(f, L, base, fixed, sizeof fixed);
	if ((rc = spec_hint(f, L, pts, s, hint, sizeof hint, e)) != ERR_OK)
		return rc;
	if (hint[0] != '\0')
		return err_set(e, ERR_INPUT, "%s %g %s for %s (%s)", t->ins->title,
			t->value, hint, base->model->name, range);
	return err_set(e, ERR_INPUT, "%s %g is out of reach for %s%s: %s",
		t->ins->title, t->value, base->model->name, fixed, range);
}

/* Find the one crossing of the target on a monotone stretch; *at is the
 * index of its left point. */
static int
locate(fitter *f, int L, const brdf_inst *base, fit_point *pts, int *np,
	int stage, int *at, err_rec *e)
{
	const fit_target *t = &f->t[L];
	char range[256], fixed[160];
	scan_summary s;
	int rc, i;

	summarise(pts, *np, t->value, &s);
	if (s.ncross == 0 && L > 0 && s.nvalid > 0 && s.nvalid < *np) {
		if ((rc = refine_edges(f, L, base, pts, np, e)) != ERR_OK)
			return rc;
		summarise(pts, *np, t->value, &s);
	}
	if (s.ncross == 0 && stage == STAGE_FINAL && s.nvalid > 0) {
		/* the scan's readings are loose: look again where they come
		 * within their noise of the target */
		int again = 0;

		for (i = 0; i < *np; i++) {
			fit_point p;

			if (!pts[i].valid || fabs(pts[i].r.value - t->value) >
			    FIT_NOISE_FACTOR * pts[i].r.err + f->accept[L][STAGE_SCAN])
				continue;
			rc = eval_point(f, L, base, pts[i].u, STAGE_FINAL, &p, e);
			if (rc != ERR_OK)
				return rc;
			if (p.valid)
				pts[i] = p;
			again = 1;
		}
		if (again)
			summarise(pts, *np, t->value, &s);
	}
	held(f, L, base, fixed, sizeof fixed);
	if (s.nvalid == 0)
		return err_set(e, ERR_INPUT, "%s %g cannot be met for %s with %s "
			"from %.4g to %.4g (at %.4g: %s)", f->t[L - 1].ins->title,
			f->t[L - 1].value, base->model->name, qname(f, base, L),
			f->v_lo[L], f->v_hi[L], value_of(f, L, pts[0].u),
			f->inner_err[L].msg);
	describe_range(f, L, base, pts, &s, range, sizeof range);
	if (s.ncross == 0)
		return refuse_unreachable(f, L, base, pts, &s, e);
	if (s.nruns_crossed > 1) {
		int a = s.cross[0], b = s.cross[s.ncross - 1];

		return err_set(e, ERR_INPUT, "%s %g is reached at more than one "
			"%s for %s%s, near %.4g and %.4g (%s): the reading is not "
			"monotone; narrow the search range", t->ins->title,
			t->value, qname(f, base, L), base->model->name, fixed,
			value_of(f, L, pts[a].u), value_of(f, L, pts[b + 1].u),
			range);
	}
	i = s.cross[0];
	if (s.ncross == 1 && step_dir(&pts[i], &pts[i + 1]) == 0 &&
	    stage == STAGE_FINAL) {
		/* flat at the scan's tolerance: look again, more closely */
		int k;

		for (k = 0; k < 2; k++) {
			fit_point p;

			rc = eval_point(f, L, base, pts[i + k].u, STAGE_FINAL, &p, e);
			if (rc != ERR_OK)
				return rc;
			if (!p.valid)
				return err_set(e, ERR_INPUT, "%s", f->inner_err[L].msg);
			pts[i + k] = p;
		}
	}
	if (s.ncross > 1 || step_dir(&pts[i], &pts[i + 1]) == 0 ||
	    above(&pts[i], t->value) == above(&pts[i + 1], t->value)) {
		int a = s.cross[0], b = s.cross[s.ncross - 1] + 1;

		return err_set(e, ERR_INPUT, "%s %g lies where the reading does "
			"not change with %s beyond its error for %s%s: %s from "
			"%.4g to %.4g reads %.4g to %.4g", t->ins->title, t->value,
			qname(f, base, L), base->model->name, fixed,
			qname(f, base, L), value_of(f, L, pts[a].u),
			value_of(f, L, pts[b].u), pts[a].r.value, pts[b].r.value);
	}
	*at = i;
	return ERR_OK;
}

/* ---- Brent on one bracket ---------------------------------------------- */

typedef struct brent_ctx {
	fitter *f;
	int L, stage, dir;
	const brdf_inst *base;
	fit_point pts[FIT_MAX_POINTS];  /* readings at this stage, by u */
	int np;
	err_rec *e;
} brent_ctx;

static int
brent_point(brent_ctx *c, double u, const fit_point **out)
{
	fitter *f = c->f;
	fit_point p;
	int i, rc;

	for (i = 0; i < c->np; i++)
		if (c->pts[i].u == u) {
			*out = &c->pts[i];
			return ERR_OK;
		}
	if ((rc = eval_point(f, c->L, c->base, u, c->stage, &p, c->e)) != ERR_OK)
		return rc;
	if (!p.valid) {
		err_set(c->e, ERR_INPUT, "%s", f->inner_err[c->L].msg);
		return FIT_ABORT_UNDEFINED;
	}
	if ((i = insert_point(c->pts, &c->np, &p)) < 0) {
		err_set(c->e, ERR_LIMIT, "too many readings in one solve");
		return ERR_LIMIT;
	}
	/* every new reading must follow the trend of its neighbours */
	if ((i > 0 && step_dir(&c->pts[i - 1], &c->pts[i]) == -c->dir) ||
	    (i + 1 < c->np && step_dir(&c->pts[i], &c->pts[i + 1]) == -c->dir)) {
		const fit_point *a = &c->pts[i > 0 ? i - 1 : i];
		const fit_point *b = &c->pts[i > 0 ? i : i + 1];

		err_set(c->e, ERR_INPUT, "%s: the reading is not monotone in %s "
			"for %s: %.6g at %s = %.6g but %.6g at %.6g",
			f->t[c->L].ins->title, qname(f, c->base, c->L),
			c->base->model->name, a->r.value, qname(f, c->base, c->L),
			value_of(f, c->L, a->u), b->r.value,
			value_of(f, c->L, b->u));
		return FIT_ABORT_NONMONO;
	}
	*out = &c->pts[i];
	return ERR_OK;
}

static int
brent_fn(double u, void *vctx, double *fx)
{
	brent_ctx *c = vctx;
	const fit_point *p;
	int rc = brent_point(c, u, &p);

	if (rc != ERR_OK)
		return rc;
	*fx = p->r.value - c->f->t[c->L].value;
	return 0;
}

/* A Brent context for level L at stage on the scan's step from a[0] to
 * a[1], with no readings yet. */
static void
brent_init(brent_ctx *c, fitter *f, int L, const brdf_inst *base, int stage,
	const fit_point *a, err_rec *e)
{
	memset(c, 0, sizeof *c);
	c->f = f;
	c->L = L;
	c->stage = stage;
	c->base = base;
	c->e = e;
	c->dir = step_dir(&a[0], &a[1]);
	if (c->dir == 0)        /* scan-stage solve on a flat step */
		c->dir = a[1].r.value >= a[0].r.value ? 1 : -1;
}

/* Brent at stage on [ua, ub] with the readings seeds[0..nseeds-1] known
 * (of any stage); *best the reading at its answer. */
static int
brent_run(brent_ctx *c, int stage, const fit_point *seeds, int nseeds,
	double ua, double ub, int max_iter, root_result *rr,
	const fit_point **best)
{
	fitter *f = c->f;
	root_opts ro;
	int k, rc;

	c->stage = stage;
	c->np = 0;
	for (k = 0; k < nseeds; k++)
		insert_point(c->pts, &c->np, &seeds[k]);
	root_opts_init(&ro);
	ro.x_abs = FIT_U_TOL * fmax(1.0, fabs(f->u_hi[c->L] - f->u_lo[c->L]));
	ro.x_rel = 0.0;
	ro.f_abs = f->accept[c->L][STAGE_FINAL];
	ro.max_iter = max_iter;
	rc = root_brent(brent_fn, c, ua, ub, &ro, rr, c->e);
	if (rc != ERR_OK && !(rc == ERR_LIMIT && stage != STAGE_FINAL))
		return rc;
	return brent_point(c, rr->x, best);
}

/*
 * dR/du at best from the readings beside it: the nearest whose
 * difference from best stands out of their noise, within the step of the
 * finite differences; NaN when there is none.
 */
static double
slope_at(const fitter *f, int L, const fit_point *pts, int np,
	const fit_point *best)
{
	double step = FIT_DIFF_STEP * (f->log[L] ? 1.0 : f->u_hi[L] - f->u_lo[L]);
	double slope = NUM_NAN, du_min = NUM_INF;
	int i;

	for (i = 0; i < np; i++) {
		const fit_point *q = &pts[i];
		double du = fabs(q->u - best->u), dr = q->r.value - best->r.value;

		if (du == 0.0 ||
		    du > 4.0 * step || du >= du_min ||
		    fabs(dr) < 10.0 * (q->r.err + best->r.err))
			continue;
		du_min = du;
		slope = dr / (q->u - best->u);
	}
	return slope;
}

/*
 * The final answer from a warm start: Brent on loose readings inside the
 * scan's bracket [a, b] until they meet the target within the final
 * acceptance, one final reading there, and Brent at the final tolerance
 * on what is left of the bracket when that one is not yet close enough.
 * FIT_WARM_MISSED when the loose readings led astray: the caller solves
 * from the scan's bracket, all readings final.
 */
static int
warm_solve(fitter *f, int L, const brdf_inst *base, const fit_point *a,
	const fit_point *b, brent_ctx *c, level_sol *sol, err_rec *e)
{
	const fit_target *t = &f->t[L];
	double acc = f->accept[L][STAGE_FINAL], other;
	fit_point seeds[2], p0;
	const fit_point *best, *q;
	root_result rr;
	err_rec le;
	int rc;

	seeds[0] = *a;
	seeds[1] = *b;
	err_clear(&le);
	c->e = &le;
	rc = brent_run(c, STAGE_SCAN, seeds, 2, a->u, b->u, FIT_WARM_ITER, &rr,
		&best);
	c->e = e;
	if (rc == ERR_NOMEM || rc == ERR_SYSTEM) {
		*e = le;
		return rc;
	}
	if (rc != ERR_OK)
		return FIT_WARM_MISSED;
	if ((rc = eval_point(f, L, base, rr.x, STAGE_FINAL, &p0, e)) != ERR_OK)
		return rc;
	if (!p0.valid)
		return FIT_WARM_MISSED;
	if (fabs(p0.r.value - t->value) <= acc) {
		sol->p = p0;
		if (L == f->n - 1) {
			insert_point(c->pts, &c->np, &p0);
			f->slope[L] = slope_at(f, L, c->pts, c->np, &p0);
		}
		return ERR_OK;
	}
	/* bracket the root with the loose reading across the target */
	other = rr.x == rr.lo ? rr.hi : rr.lo;
	if (brent_point(c, other, &q) != ERR_OK ||
	    above(&p0, t->value) == above(q, t->value))
		return FIT_WARM_MISSED;
	seeds[0] = p0;
	seeds[1] = *q;
	rc = brent_run(c, STAGE_FINAL, seeds, 2, rr.x, other, f->o->max_iter,
		&rr, &best);
	if (rc == ERR_LIMIT)
		return FIT_WARM_MISSED;
	if (rc != ERR_OK)
		return rc;
	if (best->stage != STAGE_FINAL || fabs(best->r.value - t->value) > acc)
		return FIT_WARM_MISSED;
	sol->p = *best;
	if (L == f->n - 1)
		f->slope[L] = slope_at(f, L, c->pts, c->np, best);
	return ERR_OK;
}

static int
solve_level(fitter *f, int L, const brdf_inst *base, int stage,
	level_sol *sol, err_rec *e)
{
	const fit_target *t = &f->t[L];
	fit_point *pts;
	brent_ctx *c;
	root_opts ro;
	root_result rr;
	const fit_point *pa, *pb, *best;
	int np, at, rc, widen, i;
	double span = f->u_hi[L] - f->u_lo[L], ua, ub;

	if (f->affine[L])
		return solve_spec(f, L, base, stage, sol, e);
	pts = malloc(FIT_MAX_POINTS * sizeof *pts);
	c = malloc(sizeof *c);
	if (pts == NULL || c == NULL) {
		free(pts);
		free(c);
		return err_set(e, ERR_NOMEM, "out of memory");
	}
	if (f->which[L] == FIT_SPEC)
		np = 3;
	else if (f->log[L])
		np = (int)ceil(span / log(10.0) * f->o->per_decade) + 1;
	else
		np = f->o->linear_points;
	if (np < FIT_MIN_SCAN && f->log[L])
		np = FIT_MIN_SCAN;
	if (np > FIT_MAX_POINTS / 2)
		np = FIT_MAX_POINTS / 2;
	f->have_inner_err[L] = 0;
	if ((rc = scan(f, L, base, pts, &np, e)) != ERR_OK)
		goto done;
	if ((rc = locate(f, L, base, pts, &np, stage, &at, e)) != ERR_OK)
		goto done;

	brent_init(c, f, L, base, stage, &pts[at], e);
	if (stage == STAGE_FINAL && !f->o->exhaustive) {
		rc = warm_solve(f, L, base, &pts[at], &pts[at + 1], c, sol, e);
		if (rc != FIT_WARM_MISSED)
			goto brent_failed;
		/* from the scan's bracket, read again at the final tolerance */
		brent_init(c, f, L, base, stage, &pts[at], e);
	} else if (!f->o->exhaustive) {
		/* the scan's readings are good enough for this stage */
		for (i = at; i <= at + 1; i++)
			if (f->stage_opts[L][pts[i].stage].abs_tol <=
			    f->stage_opts[L][stage].abs_tol)
				insert_point(c->pts, &c->np, &pts[i]);
	}
	/* ends at this stage; widen when the closer look moved the crossing */
	ua = pts[at].u;
	ub = pts[at + 1].u;
	for (widen = 0;; widen++) {
		int sa, sb, ia, ib;

		if ((rc = brent_point(c, ua, &pa)) != ERR_OK ||
		    (rc = brent_point(c, ub, &pb)) != ERR_OK)
			goto brent_failed;
		sa = above(pa, t->value);
		sb = above(pb, t->value);
		if (sa != sb || fabs(pa->r.value - t->value) <= f->accept[L][stage] ||
		    fabs(pb->r.value - t->value) <= f->accept[L][stage])
			break;
		/* both on one side: step outward where the target lies */
		for (ia = 0; ia < np && pts[ia].u != ua; ia++)
			;
		for (ib = 0; ib < np && pts[ib].u != ub; ib++)
			;
		if (widen == FIT_MAX_WIDEN)
			ia = -1;
		else if ((sa == 1) == (c->dir > 0))
			ia = ia > 0 && pts[ia - 1].valid ? ia - 1 : -1;
		else
			ib = ib + 1 < np && pts[ib + 1].valid ? ib + 1 : -1;
		if (ia < 0 || ib < 0 || ib >= np) {
			rc = err_set(e, ERR_INPUT, "%s %g: the crossing found by the "
				"scan is not confirmed by closer readings (%.6g and "
				"%.6g at %s = %.4g and %.4g)", t->ins->title, t->value,
				pa->r.value, pb->r.value, qname(f, base, L),
				value_of(f, L, ua), value_of(f, L, ub));
			goto done;
		}
		ua = pts[ia].u;
		ub = pts[ib].u;
	}
	root_opts_init(&ro);
	ro.x_abs = FIT_U_TOL * fmax(1.0, fabs(span));
	ro.x_rel = 0.0;
	ro.f_abs = f->accept[L][stage];
	ro.max_iter = f->o->max_iter;
	rc = root_brent(brent_fn, c, ua, ub, &ro, &rr, e);
	if (rc != ERR_OK)
		goto brent_failed;
	if ((rc = brent_point(c, rr.x, &best)) != ERR_OK)
		goto brent_failed;
	if (fabs(best->r.value - t->value) >
	    f->accept[L][stage] + FIT_NOISE_FACTOR * best->r.err) {
		rc = err_set(e, ERR_INPUT, "%s %g: the reading jumps across the "
			"target at %s = %.6g (%.6g to %.6g)", t->ins->title,
			t->value, qname(f, base, L), value_of(f, L, rr.x),
			rr.flo + t->value, rr.fhi + t->value);
		goto done;
	}
	sol->p = *best;
	if (L == f->n - 1)
		f->slope[L] = slope_at(f, L, c->pts, c->np, best);
	rc = ERR_OK;
	goto done;
brent_failed:
	if (rc == ERR_OK)
		;
	else if (rc == FIT_ABORT_NONMONO || rc == FIT_ABORT_UNDEFINED)
		rc = ERR_INPUT;
	else if (rc > 0)
		rc = err_set(e, ERR_INPUT, "fit aborted (%d)", rc);
done:
	free(pts);
	free(c);
	return rc;
}

/* ---- the public solve ------------------------------------------------- */

static int
check_problem(const brdf_inst *start, const fit_target *t, int n,
	const int *which, const fit_opts *o, err_rec *e)
{
	const brdf_model *m = start->model;
	int k;

	if (n < 1 || n > FIT_MAX_FREE)
		return err_set(e, ERR_INPUT, "%d targets: a fit takes 1 or 2", n);
	if (!m->has_lobe)
		return err_set(e, ERR_INPUT, "%s has no specular lobe: nothing "
			"to fit", m->name);
	if (!(o->tol > 0.0) || !(o->scan_tol > 0.0) || !isfinite(o->tol) ||
	    !isfinite(o->scan_tol))
		return err_set(e, ERR_INPUT, "fit tolerances must be positive");
	if (!(o->per_decade >= 1.0 && o->per_decade <= 20.0) ||
	    o->linear_points < 2 || o->max_iter < 1)
		return err_set(e, ERR_INPUT, "fit scan settings out of range");
	for (k = 0; k < n; k++) {
		if (t[k].ins == NULL)
			return err_set(e, ERR_INPUT, "target %d has no instrument",
				k + 1);
		if (!isfinite(t[k].value))
			return err_set(e, ERR_INPUT, "%s: the target is not a "
				"number", t[k].ins->title);
		if (which[k] != FIT_SPEC && (which[k] < 0 ||
		    which[k] >= m->nparams))
			return err_set(e, ERR_INPUT, "model '%s' has no parameter "
				"%d", m->name, which[k]);
	}
	if (n == 2 && which[0] == which[1])
		return err_set(e, ERR_INPUT, "%s is free twice",
			fit_quantity_name(m, which[0]));
	return ERR_OK;
}

/* Readings of every target at the material with level j moved by h. */
static int
readings_at(fitter *f, const brdf_inst *b, int j, double u, double *y,
	err_rec *e)
{
	brdf_inst m = *b;
	meter_reading r;
	int k, rc;

	if ((rc = fit_set(&m, f->which[j], value_of(f, j, u), e)) != ERR_OK)
		return rc;
	for (k = 0; k < f->n; k++) {
		if ((rc = take_reading(f, k, &m, STAGE_FINAL, &r, e)) != ERR_OK)
			return rc;
		y[k] = r.value;
	}
	return ERR_OK;
}

/* How far each quantity may move while every reading stays within tol:
 * from the Jacobian of the readings by forward differences. */
static int
uncertainties(fitter *f, fit_result *res, err_rec *e)
{
	double jac[FIT_MAX_FREE][FIT_MAX_FREE], y0[FIT_MAX_FREE];
	double y1[FIT_MAX_FREE], du[FIT_MAX_FREE];
	int j, k, rc, n = f->n;

	for (k = 0; k < n; k++)
		y0[k] = res->reading[k].value;
	for (j = 0; j < n; j++) {
		double v = fit_get(&res->material, f->which[j]);
		double u = f->log[j] ? log(v) : v;
		double h = FIT_DIFF_STEP * (f->log[j] ? 1.0 :
			f->u_hi[j] - f->u_lo[j]);

		if (n == 1 && isfinite(f->slope[0])) {
			/* the slope the solve measured */
			jac[0][0] = f->slope[0];
			continue;
		}
		if (u + h > f->u_hi[j])
			h = -h;
		if ((rc = readings_at(f, &res->material, j, u + h, y1, e)) != ERR_OK)
			return rc;
		/* the step actually taken (the value may have been clamped) */
		h = (f->log[j] ? log(value_of(f, j, u + h)) :
			value_of(f, j, u + h)) - u;
		for (k = 0; k < n; k++)
			jac[k][j] = h != 0.0 ? (y1[k] - y0[k]) / h : 0.0;
	}
	if (n == 1) {
		du[0] = jac[0][0] != 0.0 ? f->o->tol / fabs(jac[0][0]) : NUM_INF;
	} else {
		double det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];

		if (det == 0.0) {
			du[0] = du[1] = NUM_INF;
		} else {
			/* inverse rows: |du_j| <= tol (|inv_j0| + |inv_j1|) */
			du[0] = f->o->tol * (fabs(jac[1][1]) + fabs(jac[0][1])) /
				fabs(det);
			du[1] = f->o->tol * (fabs(jac[1][0]) + fabs(jac[0][0])) /
				fabs(det);
		}
	}
	for (j = 0; j < n; j++) {
		const fit_target *t = &f->t[j];
		char fixed[160];

		res->uncert[j] = f->log[j] ? res->value[j] * du[j] : du[j];
		if (du[j] <= (f->log[j] ? FIT_MAX_LOG_UNCERT :
		    FIT_MAX_LIN_UNCERT * (f->u_hi[j] - f->u_lo[j])))
			continue;
		held(f, j, &res->material, fixed, sizeof fixed);
		return err_set(e, ERR_INPUT, "%s %g lies where the reading hardly "
			"changes with %s for %s%s: a reading good to %g leaves %s "
			"%.4g uncertain by %.3g", t->ins->title, t->value,
			qname(f, &res->material, j), res->material.model->name,
			fixed, f->o->tol, qname(f, &res->material, j), res->value[j],
			res->uncert[j]);
	}
	return ERR_OK;
}

int
fit_solve(const brdf_inst *start, const fit_target *t, int n,
	const int *which, const fit_opts *o, fit_result *res, err_rec *e)
{
	fitter *f;
	level_sol sol;
	int rc, k;

	memset(res, 0, sizeof *res);
	if ((rc = check_problem(start, t, n, which, o, e)) != ERR_OK)
		return rc;
	f = calloc(1, sizeof *f);
	if (f == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	f->o = o;
	f->t = t;
	f->n = n;
	for (k = 0; k < n; k++) {
		const brdf_model *m = start->model;
		double lo, hi;

		f->which[k] = which[k];
		f->log[k] = is_log(m, which[k]);
		if ((rc = fit_default_range(start, which[k], &lo, &hi, e)) != ERR_OK)
			goto out;
		if (isfinite(o->lo[k]))
			lo = o->lo[k];
		if (isfinite(o->hi[k]))
			hi = o->hi[k];
		if (which[k] != FIT_SPEC && (lo < m->params[which[k]].lo ||
		    hi > m->params[which[k]].hi)) {
			rc = err_set(e, ERR_INPUT, "the search range [%g, %g] of %s "
				"leaves its range [%g, %g]", lo, hi,
				fit_quantity_name(m, which[k]),
				m->params[which[k]].lo, m->params[which[k]].hi);
			goto out;
		}
		if (which[k] == FIT_SPEC && !(lo >= 0.0 && hi <= 1.0)) {
			rc = err_set(e, ERR_INPUT, "the search range [%g, %g] of the "
				"specularity leaves [0, 1]", lo, hi);
			goto out;
		}
		if (!(lo < hi) || (f->log[k] && !(lo > 0.0))) {
			rc = err_set(e, ERR_INPUT, "bad search range [%g, %g] for %s%s",
				lo, hi, fit_quantity_name(m, which[k]),
				f->log[k] ? " (a log scale needs lo > 0)" : "");
			goto out;
		}
		f->v_lo[k] = lo;
		f->v_hi[k] = hi;
		f->u_lo[k] = f->log[k] ? log(lo) : lo;
		f->u_hi[k] = f->log[k] ? log(hi) : hi;
	}
	for (k = 0; k < n; k++) {
		meter_opts *so = f->stage_opts[k];
		int st;

		for (st = 0; st < NSTAGES; st++) {
			so[st] = o->meter;
			/* the absolute tolerance governs; relative only as a
			 * floor */
			so[st].rel_tol = 1e-9;
		}
		so[STAGE_SCAN].abs_tol = fmax(o->scan_tol, o->tol);
		so[STAGE_FINAL].abs_tol = FIT_FINAL_FRACTION * o->tol;
		so[STAGE_COARSE].abs_tol = o->exhaustive ? so[STAGE_SCAN].abs_tol :
			fmax(so[STAGE_SCAN].abs_tol, FIT_COARSE_FRACTION *
			fabs(t[k].value));
		f->accept[k][STAGE_SCAN] = 2.0 * so[STAGE_SCAN].abs_tol;
		f->accept[k][STAGE_COARSE] = 2.0 * so[STAGE_COARSE].abs_tol;
		f->accept[k][STAGE_FINAL] = FIT_ACCEPT_FRACTION * o->tol;
		/* the innermost level only: nothing is solved inside it */
		f->affine[k] = !o->exhaustive && k == 0 && which[k] == FIT_SPEC &&
			t[k].ins->kind != METER_DOI;
		f->spec_hint[k] = 1.0;
		f->slope[k] = NUM_NAN;
		narrow_end(f, k, start, &f->narrow[k]);
	}
	meter_work_init(&f->w);

	rc = solve_level(f, n - 1, start, STAGE_FINAL, &sol, e);
	if (rc != ERR_OK)
		goto out_work;
	res->material = sol.p.mat;
	res->nfree = n;
	for (k = 0; k < n; k++) {
		res->which[k] = which[k];
		res->value[k] = fit_get(&res->material, which[k]);
	}
	res->reading[n - 1] = sol.p.r;
	if (n == 2)             /* the level below's, solved at the answer */
		res->reading[0] = sol.p.low;
	rc = uncertainties(f, res, e);
out_work:
	res->evals = f->evals;
	res->readings = f->readings;
	meter_work_free(&f->w);
out:
	free(f);
	return rc;
}

int
fit_targets_like(const brdf_inst *ref, const meter_instrument *const *ins,
	int n, const fit_opts *o, fit_target *t, meter_reading *r, err_rec *e)
{
	meter_opts mo = o->meter;
	meter_work w;
	int k, rc = ERR_OK;

	mo.rel_tol = 1e-9;
	mo.abs_tol = FIT_FINAL_FRACTION * o->tol;
	meter_work_init(&w);
	for (k = 0; k < n && rc == ERR_OK; k++) {
		meter_reading rd;

		rc = meter_read(ins[k], NULL, ref, &mo, &w, &rd, e);
		if (rc == ERR_OK && rd.status != CUB_CONVERGED)
			rc = err_set(e, ERR_LIMIT, "%s: the reading of the reference "
				"did not converge", ins[k]->id);
		if (rc == ERR_OK) {
			t[k].ins = ins[k];
			t[k].value = rd.value;
			if (r != NULL)
				r[k] = rd;
		}
	}
	meter_work_free(&w);
	return rc;
}
