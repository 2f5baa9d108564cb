/*
 * fit_summary.c -- what a fit reports: the material with the readings
 * beside it, as a table, as text for reading, and as comment lines.
 */
#include "fit.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/num.h"

int
fit_summary_make(fit_summary *s, const brdf_inst *b, const fit_result *fr,
	const fit_target *t, int nt, const meter_instrument *const *extra,
	int nextra, const fit_opts *o, err_rec *e)
{
	const meter_instrument *def[3];
	int k, rc;

	memset(s, 0, sizeof *s);
	s->material = *b;
	if (fr != NULL) {
		s->fit = *fr;
		s->evals = fr->evals;
		s->readings = fr->readings;
	}
	if (extra == NULL && nt == 0) {
		nextra = fit_report_default(def, 3);
		extra = def;
	}
	if (nt < 0 || nextra < 0 || nt + nextra > FIT_MAX_REPORT)
		return err_set(e, ERR_INPUT, "at most %d readings to report",
			FIT_MAX_REPORT);
	for (k = 0; k < nt; k++) {
		s->ins[k] = t[k].ins;
		s->target[k] = t[k].value;
		/* the fit's readings at the solution, one per target */
		if (fr != NULL && k < fr->nfree)
			s->r[k] = fr->reading[k];
	}
	for (k = 0; k < nextra; k++) {
		s->ins[nt + k] = extra[k];
		s->target[nt + k] = NUM_NAN;
	}
	rc = fit_report(b, extra, nextra, o, s->r + nt, &s->evals, e);
	if (rc != ERR_OK)
		return rc;
	s->readings += nextra;
	s->n = nt + nextra;
	return ERR_OK;
}

/* Index of which among the solved quantities, or -1. */
static int
solved(const fit_result *r, int which)
{
	int k;

	for (k = 0; k < r->nfree; k++)
		if (r->which[k] == which)
			return k;
	return -1;
}

static int
written(FILE *fp, err_rec *e)
{
	if (ferror(fp))
		return err_set(e, ERR_SYSTEM, "cannot write the summary");
	return ERR_OK;
}

int
fit_summary_tsv(FILE *fp, const fit_summary *s, err_rec *e)
{
	const brdf_inst *b = &s->material;
	const brdf_model *m = b->model;
	int k, j;

	fprintf(fp, "model\tspec\tspec_err");
	for (k = 0; k < m->nparams; k++)
		fprintf(fp, "\t%s\t%s_err", m->params[k].name, m->params[k].name);
	for (k = 0; k < s->n; k++)
		fprintf(fp, "\t%s\t%s_err", s->ins[k]->column, s->ins[k]->column);
	fprintf(fp, "\tevals\n%s", m->name);
	for (k = -1; k < m->nparams; k++) {
		double v = k < 0 ? b->spec : b->p[k];

		j = solved(&s->fit, k < 0 ? FIT_SPEC : k);
		if (j >= 0)
			fprintf(fp, "\t%.9g\t%.3g", v, s->fit.uncert[j]);
		else
			fprintf(fp, "\t%.9g\t-", v);
	}
	for (k = 0; k < s->n; k++)
		fprintf(fp, "\t%.6f\t%.3g", s->r[k].value, s->r[k].err);
	fprintf(fp, "\t%ld\n", s->evals);
	return written(fp, e);
}

int
fit_summary_text(FILE *fp, const fit_summary *s, const fit_opts *o,
	err_rec *e)
{
	const brdf_inst *b = &s->material;
	const brdf_model *m = b->model;
	int k, j;

	fprintf(fp, "model %s: %s\n", m->name, m->summary);
	fprintf(fp, "colour %g %g %g, %s%s\n\n", b->colour[0], b->colour[1],
		b->colour[2], b->metal ? "metal" : "plastic",
		o->meter.fresnel_scale && !m->has_fresnel ?
		", lobe Fresnel-scaled at each meter angle" : "");
	for (k = -1; k < m->nparams; k++) {
		const char *name = k < 0 ? "specularity" : m->params[k].name;
		double v = k < 0 ? b->spec : b->p[k];

		j = solved(&s->fit, k < 0 ? FIT_SPEC : k);
		if (j >= 0)
			fprintf(fp, "  %-12s %14.9g  +- %-9.2g solved\n", name, v,
				s->fit.uncert[j]);
		else
			fprintf(fp, "  %-12s %14.9g\n", name, v);
	}
	fprintf(fp, "\n");
	for (k = 0; k < s->n; k++) {
		fprintf(fp, "  %-32s %-4s %12.4f  +- %-9.2g", s->ins[k]->title,
			s->ins[k]->column, s->r[k].value, s->r[k].err);
		if (!isnan(s->target[k]))
			fprintf(fp, " target %g", s->target[k]);
		fprintf(fp, "\n");
	}
	if (s->fit.nfree > 0)
		fprintf(fp, "\nreading tolerance %g; uncertainties: the change "
			"that moves a reading by it\n", o->tol);
	fprintf(fp, "%ld model evaluations in %ld readings\n", s->evals,
		s->readings);
	return written(fp, e);
}

void
fit_summary_line(const fit_summary *s, int k, const fit_opts *o, char *buf,
	size_t cap)
{
	const meter_instrument *ins = s->ins[k];
	size_t len;

	snprintf(buf, cap, "%s%s %.4f", ins->title, ins->kind == METER_HAZE &&
		o->meter.haze_sum ? ", both sides added," : "", s->r[k].value);
	len = strlen(buf);
	if (!isnan(s->target[k]) && len < cap)
		snprintf(buf + len, cap - len, " (target %g)", s->target[k]);
}
