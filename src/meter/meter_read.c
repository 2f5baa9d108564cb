/*
 * meter_read.c -- readings: gloss, haze, DOI and haze index from the
 * sample's and the standard's fluxes, within one evaluation budget.
 */
#include "meter.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "base/num.h"
#include "meter_int.h"

void
meter_opts_init(meter_opts *o)
{
	memset(o, 0, sizeof *o);
	o->rel_tol = 1e-5;
	o->abs_tol = 1e-3;
	o->max_evals = 0;
	o->fresnel_scale = 0;
	o->weighting = BRDF_WEIGHT_SRGB;
}

long
meter_budget(const meter_opts *o)
{
	double scale;

	if (o->max_evals != 0)
		return o->max_evals;
	/* measured costs grow about 2.5 times per factor 1000 of rel_tol */
	scale = o->rel_tol > 0.0 && o->rel_tol < 1e-5 ?
		cbrt(1e-5 / o->rel_tol) : 1.0;
	return (long)(METER_BUDGET_DEFAULT * fmin(scale, 1e3));
}

void
meter_work_init(meter_work *w)
{
	cub_work_init(&w->outer);
	cub_work_init(&w->inner);
}

void
meter_work_free(meter_work *w)
{
	cub_work_free(&w->outer);
	cub_work_free(&w->inner);
}

/* Add a flux's evaluations and status to a reading. */
static void
account(meter_reading *r, long evals, int status)
{
	r->evals += evals;
	if (status != CUB_CONVERGED && r->status == METER_CONVERGED) {
		r->status = METER_BUDGET;
		snprintf(r->note, sizeof r->note, "evaluation budget spent; "
			"the reading has not converged");
	}
}

/* Mark r undefined: no number, and why. */
static void
undefined(meter_reading *r, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

static void
undefined(meter_reading *r, const char *fmt, ...)
{
	va_list ap;

	r->status = METER_UNDEFINED;
	r->value = r->err = NUM_NAN;
	r->side[0] = r->side[1] = NUM_NAN;
	va_start(ap, fmt);
	vsnprintf(r->note, sizeof r->note, fmt, ap);
	va_end(ap);
}

/* Budget left for the next flux of a reading. */
static meter_opts
remaining(const meter_opts *o, const meter_reading *r)
{
	meter_opts left = *o;

	left.max_evals = o->max_evals - r->evals;
	return left;
}

/* The standard's flux into the specular receptor, accounted in r. */
static int
standard_flux(const meter_geom *g, const meter_opts *o, meter_work *w,
	meter_reading *r, double *fs, double *es, err_rec *e)
{
	long ev;
	int rc = meter_mirror_flux(g, 0.0, g->std_ior, o, w, fs, es, &ev, e);

	if (rc == ERR_OK)
		account(r, ev, CUB_CONVERGED);
	return rc;
}

/* The sample's flux into the receptor at offset with the reading's
 * tolerances and what is left of its budget, accounted in r. */
static int
sample_flux(const meter_geom *g, double offset, const brdf_inst *b,
	const meter_opts *o, meter_work *w, double abs_flux,
	meter_reading *r, double *fx, double *ex, int *st, err_rec *e)
{
	meter_opts left = remaining(o, r);
	long ev;
	int rc = meter_flux_tol(g, offset, b, &left, o->rel_tol, abs_flux, w, fx, ex,
		&ev, st, NULL, e);

	if (rc == ERR_OK)
		account(r, ev, *st);
	return rc;
}

/* 100 x / s and its error from both errors. */
static void
percent(double x, double ex, double s, double es, double *v, double *err)
{
	*v = 100.0 * x / s;
	*err = 100.0 * (ex / s + fabs(x) * es / (s * s));
}

static int
read_gloss(const meter_geom *g, const brdf_inst *b, const meter_opts *o,
	meter_work *w, meter_reading *r, err_rec *e)
{
	double fs, es, fx, ex;
	int st, rc;

	if ((rc = standard_flux(g, o, w, r, &fs, &es, e)) != ERR_OK ||
	    (rc = sample_flux(g, 0.0, b, o, w, o->abs_tol / 100.0 * fs, r, &fx,
	    &ex, &st, e)) != ERR_OK)
		return rc;
	percent(fx, ex, fs, es, &r->value, &r->err);
	return ERR_OK;
}

/* Side fluxes at +-offset in percent of a reference flux. */
static int
read_sides(const meter_geom *g, double offset, const brdf_inst *b,
	const meter_opts *o, meter_work *w, double ref, double ref_err,
	double abs_flux, meter_reading *r, double err_side[2], err_rec *e)
{
	static const double sign[2] = { 1.0, -1.0 };
	int k, rc, st;

	for (k = 0; k < 2; k++) {
		double fx, ex;

		rc = sample_flux(g, sign[k] * offset, b, o, w, abs_flux, r, &fx,
			&ex, &st, e);
		if (rc != ERR_OK)
			return rc;
		percent(fx, ex, ref, ref_err, &r->side[k], &err_side[k]);
	}
	return ERR_OK;
}

static int
read_haze(const meter_geom *g, double offset, const brdf_inst *b,
	const meter_opts *o, meter_work *w, meter_reading *r, err_rec *e)
{
	double fs, es, err_side[2], weight = o->haze_sum ? 1.0 : 0.5;
	int rc;

	if ((rc = standard_flux(g, o, w, r, &fs, &es, e)) != ERR_OK ||
	    (rc = read_sides(g, offset, b, o, w, fs, es, o->abs_tol / 100.0 * fs,
	    r, err_side, e)) != ERR_OK)
		return rc;
	r->value = weight * (r->side[0] + r->side[1]);
	r->err = weight * (err_side[0] + err_side[1]);
	return ERR_OK;
}

/*
 * DOI = 100 (R_s - R_off) / R_s through the narrow receptor: only ratios
 * of sample fluxes enter, so the standard only sets the tolerance scale.
 */
static int
read_doi(const meter_geom *g, double offset, const brdf_inst *b,
	const meter_opts *o, meter_work *w, meter_reading *r, err_rec *e)
{
	double fs, es, rs, ers, err_side[2], abs_flux;
	int rc, st, k;

	if ((rc = standard_flux(g, o, w, r, &fs, &es, e)) != ERR_OK)
		return rc;
	abs_flux = o->abs_tol / 100.0 * fs;
	if ((rc = sample_flux(g, 0.0, b, o, w, abs_flux, r, &rs, &ers, &st,
	    e)) != ERR_OK)
		return rc;
	if (st != CUB_CONVERGED) {      /* budget spent on R_s already */
		r->value = NUM_NAN;
		r->err = NUM_INF;
		return ERR_OK;
	}
	/* at the level of stray tails R_s is no image to compare the sides
	 * with (a white diffuser sends 4e-4 of the standard's flux) */
	if (!(rs >= METER_MIN_REFERENCE * fs)) {
		undefined(r, "DOI is undefined: specular flux %.2g of the "
			"standard's", rs / fs);
		return ERR_OK;
	}
	/* the sides in percent of R_s */
	rc = read_sides(g, offset, b, o, w, rs, ers, abs_flux, r, err_side, e);
	if (rc != ERR_OK)
		return rc;
	r->value = 100.0 - 0.5 * (r->side[0] + r->side[1]);
	r->err = 0.5 * (err_side[0] + err_side[1]);
	for (k = 0; k < 2; k++)
		r->side[k] = 100.0 - r->side[k];
	return ERR_OK;
}

int
meter_read(const meter_instrument *ins, const meter_geom *geom,
	const brdf_inst *b, const meter_opts *o, meter_work *w,
	meter_reading *out, err_rec *e)
{
	const meter_geom *g = geom != NULL ? geom : &ins->geom;
	meter_opts eff = *o;
	int rc;

	memset(out, 0, sizeof *out);
	out->status = METER_CONVERGED;
	out->side[0] = out->side[1] = NUM_NAN;
	if (!(o->rel_tol > 0.0 && o->rel_tol < 1.0) || !(o->abs_tol >= 0.0))
		return err_set(e, ERR_INPUT, "tolerance out of range");
	eff.max_evals = meter_budget(o);
	o = &eff;
	if (o->max_evals < 1000)
		return err_set(e, ERR_INPUT, "evaluation budget %ld is below 1000",
			o->max_evals);
	switch (ins->kind) {
	case METER_GLOSS:
		rc = read_gloss(g, b, o, w, out, e);
		break;
	case METER_HAZE:
		rc = read_haze(g, ins->offset, b, o, w, out, e);
		break;
	case METER_DOI:
		rc = read_doi(g, ins->offset, b, o, w, out, e);
		break;
	case METER_HAZE_INDEX: {
		/* the two standard geometries, with the sample's turn, tilt
		 * and standard */
		const meter_instrument *i60 = meter_instrument_find("d523-60");
		const meter_instrument *i20 = meter_instrument_find("d523-20");
		meter_geom geo60 = i60->geom, geo20 = i20->geom;
		meter_reading g60, g20;
		meter_opts left = *o;

		geo60.rotation = geo20.rotation = g->rotation;
		geo60.tilt = geo20.tilt = g->tilt;
		geo60.std_ior = geo20.std_ior = g->std_ior;
		rc = meter_read(i60, &geo60, b, o, w, &g60, e);
		if (rc != ERR_OK)
			return rc;
		left.max_evals = o->max_evals - g60.evals;
		if (left.max_evals < 1000) {    /* nothing left for G20 */
			out->value = NUM_NAN;
			out->err = NUM_INF;
			out->evals = g60.evals;
			out->status = METER_BUDGET;
			snprintf(out->note, sizeof out->note, "evaluation "
				"budget spent on G60; nothing left for G20");
			break;
		}
		rc = meter_read(i20, &geo20, b, &left, w, &g20, e);
		if (rc != ERR_OK)
			return rc;
		out->value = g60.value - g20.value;
		out->err = g60.err + g20.err;
		out->evals = g60.evals + g20.evals;
		/* the worse of the two, with its reason */
		if (g20.status > g60.status)
			g60 = g20;
		out->status = g60.status;
		memcpy(out->note, g60.note, sizeof out->note);
		break;
	}
	default:
		rc = err_set(e, ERR_INPUT, "unknown instrument kind");
	}
	if (rc != ERR_OK)
		return rc;
	if (out->status == METER_CONVERGED &&
	    (!isfinite(out->value) || !isfinite(out->err) ||
	    ((ins->kind == METER_HAZE || ins->kind == METER_DOI) &&
	    !(isfinite(out->side[0]) && isfinite(out->side[1])))))
		undefined(out, "the reading is not a finite number");
	else if (out->status == METER_BUDGET && !isfinite(out->value))
		out->err = NUM_INF;
	return ERR_OK;
}
