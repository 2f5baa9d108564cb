/*
 * report.c -- the instruments a glossmeter run reads and the rows of its
 * tables.
 */
#include "report.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "base/num.h"
#include "fit/fit.h"

int
report_geom_any(const report_geom *g)
{
	return g->have_theta || g->have_src || g->have_rec ||
	    g->have_offset || g->have_std || g->have_rot || g->have_tilt;
}

static void
apply(meter_instrument *ins, const report_geom *g)
{
	if (g->have_theta)
		ins->geom.theta = g->theta;
	if (g->have_src)
		memcpy(ins->geom.src, g->src, sizeof g->src);
	if (g->have_rec)
		memcpy(ins->geom.rec, g->rec, sizeof g->rec);
	if (g->have_offset)
		ins->offset = g->offset;
	if (g->have_std)
		ins->geom.std_ior = g->std_ior;
	if (g->have_rot)
		ins->geom.rotation = g->rotation;
	if (g->have_tilt)
		ins->geom.tilt = g->tilt;
}

int
report_select(const meter_instrument *const *mi, int n,
	const report_geom *g, report_sel *out, err_rec *e)
{
	int i;

	if (mi == NULL)
		n = meter_instrument_count();
	if (n > REPORT_MAX_INSTR)
		return err_set(e, ERR_INPUT, "at most %d instruments",
		    REPORT_MAX_INSTR);
	for (i = 0; i < n; i++) {
		const meter_instrument *src = mi == NULL ?
		    meter_instrument_at(i) : mi[i];
		meter_instrument *m = &out->ins[i];

		*m = src != NULL ? *src :
		    meter_instrument_custom(g->have_offset ? g->offset : 0.0);
		if (m->kind == METER_HAZE_INDEX) {
			/* defined on the D523 instruments: only the sample's
			 * turn and tilt and the standard apply */
			report_geom sample = *g;

			sample.have_theta = sample.have_src = sample.have_rec = 0;
			sample.have_offset = 0;
			apply(m, &sample);
		} else {
			apply(m, g);
		}
		if (m->kind == METER_GLOSS && m->offset != 0.0)
			m->kind = METER_HAZE;
		if (meter_geom_check(&m->geom, m->offset, e) != ERR_OK) {
			err_prefix(e, "%s", m->id);
			return ERR_INPUT;
		}
	}
	out->n = n;
	return ERR_OK;
}

const char *
report_status_name(int status)
{
	return status == METER_CONVERGED ? "converged" :
	    status == METER_BUDGET ? "budget" : "undefined";
}

/* Whether the lobe is scaled by the standard's Fresnel factor. */
static int
fresnel_applied(const brdf_inst *b, const meter_opts *o)
{
	return o->fresnel_scale && b->model->has_lobe && !b->model->has_fresnel;
}

double
report_fresnel(const meter_instrument *m, const brdf_inst *b,
	const meter_opts *o)
{
	if (!fresnel_applied(b, o))
		return 1.0;
	if (m->kind == METER_HAZE_INDEX)
		return NUM_NAN;         /* two angles, two factors */
	return num_fresnel_dielectric(m->geom.std_ior,
	    cos(m->geom.theta * NUM_DEGREE));
}

static int
checked(FILE *fp, err_rec *e)
{
	if (!ferror(fp))
		return ERR_OK;
	if (errno == 0)
		errno = EIO;
	return err_set(e, ERR_SYSTEM, "cannot write the readings: %s",
	    strerror(errno));
}

/* v in width columns with prec digits, %f (fixed) or %g, or a dash when
 * it is not finite. */
static void
print_num(FILE *fp, double v, int width, int prec, int fixed)
{
	if (!isfinite(v))
		fprintf(fp, "%*s", width, "-");
	else if (fixed)
		fprintf(fp, "%*.*f", width, prec, v);
	else
		fprintf(fp, "%*.*g", width, prec, v);
}

static int
has_sides(const meter_instrument *m)
{
	return m->kind == METER_HAZE || m->kind == METER_DOI;
}

int
report_header(FILE *fp, const meter_opts *o, int human, err_rec *e)
{
	if (human)
		fprintf(fp, "%-9s %-32s %12s %10s %10s\n", "instrument", "reading",
		    "value", "error", "evals");
	else
		fprintf(fp, "instrument\treading\tvalue\terror\tevals\tstatus\t"
		    "fresnel%s\n", o->sides ? "\tplus\tminus" : "");
	return checked(fp, e);
}

int
report_row(FILE *fp, const meter_instrument *m, const meter_reading *r,
	const brdf_inst *b, const meter_opts *o, int human, err_rec *e)
{
	double f;

	if (human) {
		fprintf(fp, "%-10s %-32s ", m->id, m->title);
		print_num(fp, r->value, 12, 4, 1);
		fprintf(fp, " ");
		print_num(fp, r->err, 10, 2, 0);
		fprintf(fp, " %10ld%s\n", r->evals, r->status == METER_CONVERGED ?
		    "" : r->status == METER_BUDGET ? "  (budget spent)" :
		    "  (undefined)");
		if (o->sides && has_sides(m)) {
			fprintf(fp, "%-10s %-32s ", "", "  side toward the source");
			print_num(fp, r->side[0], 12, 4, 1);
			fprintf(fp, "\n%-10s %-32s ", "", "  side away from the source");
			print_num(fp, r->side[1], 12, 4, 1);
			fprintf(fp, "\n");
		}
		return checked(fp, e);
	}
	fprintf(fp, "%s\t%s\t", m->id, m->column);
	print_num(fp, r->value, 0, 6, 1);
	fprintf(fp, "\t");
	print_num(fp, r->err, 0, 3, 0);
	fprintf(fp, "\t%ld\t%s\t", r->evals, report_status_name(r->status));
	f = report_fresnel(m, b, o);
	if (isnan(f))
		fprintf(fp, "-");
	else
		fprintf(fp, "%.6g", f);
	if (o->sides && has_sides(m)) {
		fprintf(fp, "\t");
		print_num(fp, r->side[0], 0, 6, 1);
		fprintf(fp, "\t");
		print_num(fp, r->side[1], 0, 6, 1);
	} else if (o->sides) {
		fprintf(fp, "\t-\t-");
	}
	fprintf(fp, "\n");
	return checked(fp, e);
}

int
report_material(FILE *fp, const brdf_inst *b, const char *title,
	const char *note, const meter_opts *o, err_rec *e)
{
	const brdf_model *m = b->model;
	int k;

	if (title != NULL)
		fprintf(fp, "material %s\n", title);
	fprintf(fp, "model %s: %s\n", m->name, m->summary);
	if (m->lobe_ctx == NULL) {
		fprintf(fp, "colour %g %g %g, specularity %g, %s", b->colour[0],
		    b->colour[1], b->colour[2], b->spec, b->metal ? "metal" :
		    "plastic");
		for (k = 0; k < m->nparams; k++)
			fprintf(fp, ", %s %g", m->params[k].name, b->p[k]);
		fprintf(fp, "\n");
	}
	if (note != NULL && note[0] != '\0')
		fprintf(fp, "note: %s\n", note);
	fprintf(fp, "Fresnel scaling: %s\n", !o->fresnel_scale ? "off" :
	    m->has_fresnel ? "off (the model has its own Fresnel term)" :
	    "specular part times F(standard, meter angle)");
	fprintf(fp, "luminance weights: %s\n\n", o->weighting == BRDF_WEIGHT_SRGB ?
	    "sRGB (0.2126, 0.7152, 0.0722)" :
	    "Radiance (0.265, 0.670, 0.065)");
	return checked(fp, e);
}

double
report_sweep_value(double lo, double hi, long n, long k, int log_scale)
{
	double t = n > 1 ? (double)k / (double)(n - 1) : 0.0;

	return log_scale ? lo * pow(hi / lo, t) : lo + (hi - lo) * t;
}

int
report_sweep_plan(const brdf_inst *base, const char *param, double lo,
	double hi, int scale, int *which, int *log_scale, err_rec *e)
{
	brdf_inst probe = *base;
	int rc;

	if ((rc = fit_quantity_find(base->model, param, which, e)) != ERR_OK)
		return rc;
	*log_scale = scale != 0 ? scale == 2 :
	    *which != FIT_SPEC && base->model->params[*which].log_scale;
	if (*log_scale && !(lo > 0.0 && hi > 0.0))
		return err_set(e, ERR_INPUT, "a log sweep needs positive bounds "
		    "(or -lin)");
	if ((rc = fit_set(&probe, *which, lo, e)) != ERR_OK ||
	    (rc = fit_set(&probe, *which, hi, e)) != ERR_OK)
		return rc;
	return ERR_OK;
}

int
report_sweep_header(FILE *fp, const char *param, const report_sel *sel,
	err_rec *e)
{
	int i;

	fprintf(fp, "%s", param);
	for (i = 0; i < sel->n; i++)
		fprintf(fp, "\t%s\t%s_err", sel->ins[i].column, sel->ins[i].column);
	fprintf(fp, "\n");
	return checked(fp, e);
}

void
report_sweep_cell(FILE *fp, const meter_reading *r)
{
	fprintf(fp, "\t");
	print_num(fp, r->value, 0, 6, 1);
	fprintf(fp, "\t");
	print_num(fp, r->err, 0, 3, 0);
}
