/*
 * fit_plan.c -- what a fit solves, what it matches and how the readings
 * beside it are taken: the choices glossfit offers, made once here.
 */
#include "fit.h"

#include <string.h>

#include "base/num.h"
#include "base/parse.h"

static const char *
quantities(int n)
{
	return n == 1 ? "quantity" : "quantities";
}

/* The quantities of a comma-separated list of names. */
static int
plan_list(const brdf_model *m, const char *list, fit_plan *p, err_rec *e)
{
	const char *s = list;
	int rc;

	p->nfree = 0;
	while (*s != '\0') {
		size_t len = strcspn(s, ",");
		char name[64];

		if (len > 0) {
			if (p->nfree == FIT_MAX_FREE)
				return err_set(e, ERR_INPUT, "-fit: at most %d quantities",
					FIT_MAX_FREE);
			if (len >= sizeof name)
				return err_set(e, ERR_INPUT, "-fit: '%.*s' is no "
					"quantity", (int)len, s);
			memcpy(name, s, len);
			name[len] = '\0';
			rc = fit_quantity_find(m, name, &p->which[p->nfree++], e);
			if (rc != ERR_OK)
				return rc;
		}
		s += len + (s[len] == ',');
	}
	if (p->nfree == 0)
		return err_set(e, ERR_INPUT, "-fit names nothing");
	return ERR_OK;
}

int
fit_plan_make(const brdf_model *m, const char *fit_list, int ntargets,
	int like, const meter_instrument *const *match, int nmatch,
	fit_plan *p, err_rec *e)
{
	static const char *const one[] = { "rough" };
	static const char *const two[] = { "spec", "rough" };
	int k, rc;

	memset(p, 0, sizeof *p);
	if (like && ntargets > 0)
		return err_set(e, ERR_INPUT, "-like takes its targets from the "
			"reference (-match), not -t");
	if (!like && nmatch > 0)
		return err_set(e, ERR_INPUT, "-match needs -like");
	if (fit_list != NULL) {
		if ((rc = plan_list(m, fit_list, p, e)) != ERR_OK)
			return rc;
	} else {
		/* one target (or a reference): the roughness; two: the
		 * specularity and the roughness */
		p->nfree = like ? 1 : ntargets;
		for (k = 0; k < p->nfree && p->nfree <= FIT_MAX_FREE; k++) {
			rc = fit_quantity_find(m, p->nfree == 1 ? one[k] : two[k],
				&p->which[k], e);
			if (rc != ERR_OK)
				return rc;
		}
	}
	if (!like) {
		if (p->nfree != ntargets)
			return err_set(e, ERR_INPUT, "%d %s to fit but %d target%s",
				p->nfree, quantities(p->nfree), ntargets,
				ntargets == 1 ? "" : "s");
		return ERR_OK;
	}
	if (nmatch == 0) {
		/* the 60 degree gloss, with the 20 degree one for a second
		 * quantity */
		if (p->nfree == 2)
			p->match[p->nmatch++] = meter_instrument_find("d523-20");
		p->match[p->nmatch++] = meter_instrument_find("d523-60");
	} else {
		for (k = 0; k < nmatch && k < FIT_MAX_FREE; k++)
			p->match[k] = match[k];
		p->nmatch = nmatch;
	}
	if (p->nmatch != p->nfree)
		return err_set(e, ERR_INPUT, "%d %s to fit but %d instrument%s to "
			"match", p->nfree, quantities(p->nfree), p->nmatch,
			p->nmatch == 1 ? "" : "s");
	return ERR_OK;
}

int
fit_plan_range(const fit_plan *p, const brdf_model *m, const char *name,
	double lo, double hi, fit_opts *o, err_rec *e)
{
	int q, j, rc;

	if ((rc = fit_quantity_find(m, name, &q, e)) != ERR_OK)
		return rc;
	for (j = 0; j < p->nfree && p->which[j] != q; j++)
		;
	if (j == p->nfree)
		return err_set(e, ERR_INPUT, "-range: %s is not being fitted",
			name);
	o->lo[j] = lo;
	o->hi[j] = hi;
	return ERR_OK;
}

int
fit_report_default(const meter_instrument **ins, int max)
{
	static const char *const ids[] = { "d523-20", "d523-60", "d523-85" };
	int k;

	for (k = 0; k < 3 && k < max; k++)
		ins[k] = meter_instrument_find(ids[k]);
	return k;
}

void
fit_report_opts(const fit_opts *o, meter_opts *mo)
{
	*mo = o->meter;
	mo->rel_tol = 1e-9;
	mo->abs_tol = 0.1 * o->tol;
}

int
fit_report(const brdf_inst *b, const meter_instrument *const *ins, int n,
	const fit_opts *o, meter_reading *r, long *evals, err_rec *e)
{
	meter_opts mo;
	meter_work w;
	int k, rc = ERR_OK;

	fit_report_opts(o, &mo);
	meter_work_init(&w);
	for (k = 0; k < n && rc == ERR_OK; k++) {
		rc = meter_read(ins[k], NULL, b, &mo, &w, &r[k], e);
		if (rc == ERR_OK && r[k].status != METER_CONVERGED)
			rc = err_set(e, ERR_LIMIT, "%s: %s", ins[k]->id, r[k].note);
		if (rc == ERR_OK)
			*evals += r[k].evals;
	}
	meter_work_free(&w);
	return rc;
}

int
fit_request_target(fit_request *rq, const char *what, const char *id,
	const char *value, err_rec *e)
{
	const meter_instrument *m = meter_instrument_find(id);

	if (m == NULL)
		return err_set(e, ERR_INPUT, "%s: unknown instrument '%s' (try "
			"-list)", what, id);
	if (rq->nt == FIT_MAX_FREE)
		return err_set(e, ERR_INPUT, "at most %d targets", FIT_MAX_FREE);
	rq->t[rq->nt].ins = m;
	return parse_real(value, what, -1e9, 1e9, &rq->t[rq->nt++].value, e);
}

int
fit_request_range(fit_request *rq, const char *what, const char *q,
	const char *lo, const char *hi, err_rec *e)
{
	int rc;

	if (rq->nrange == FIT_MAX_FREE)
		return err_set(e, ERR_INPUT, "at most %d %s options",
			FIT_MAX_FREE, what);
	rq->range_q[rq->nrange] = q;
	if ((rc = parse_real(lo, what, -1e300, 1e300,
	    &rq->range[rq->nrange][0], e)) != ERR_OK ||
	    (rc = parse_real(hi, what, -1e300, 1e300,
	    &rq->range[rq->nrange][1], e)) != ERR_OK)
		return rc;
	rq->nrange++;
	return ERR_OK;
}

int
fit_run(const brdf_inst *start, const fit_request *rq, fit_opts *o,
	fit_summary *sum, err_rec *e)
{
	fit_plan plan;
	fit_target t[FIT_MAX_FREE];
	fit_result fr;
	int nt = rq->nt, k, rc;

	rc = fit_plan_make(start->model, rq->fit_list, rq->nt, rq->like != NULL,
		rq->match, rq->nmatch, &plan, e);
	if (rc != ERR_OK)
		return rc;
	memcpy(t, rq->t, sizeof t);
	if (rq->like != NULL) {
		rc = fit_targets_like(rq->like, plan.match, plan.nmatch, o, t,
			NULL, e);
		if (rc != ERR_OK)
			return rc;
		nt = plan.nmatch;
	}
	for (k = 0; k < rq->nrange; k++) {
		rc = fit_plan_range(&plan, start->model, rq->range_q[k],
			rq->range[k][0], rq->range[k][1], o, e);
		if (rc != ERR_OK)
			return rc;
	}
	if (plan.nfree == 0)
		return fit_summary_make(sum, start, NULL, t, nt, rq->report,
			rq->nreport, o, e);
	rc = fit_solve(start, t, plan.nfree, plan.which, o, &fr, e);
	if (rc != ERR_OK)
		return rc;
	return fit_summary_make(sum, &fr.material, &fr, t, nt, rq->report,
		rq->nreport, o, e);
}
