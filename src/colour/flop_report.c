/* The reports of a fit of multi-angle readings (see flop_plan.h). */
#include "flop_plan.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "radout/radw.h"

static void
print_angles(FILE *fp, const flop_curve *c)
{
	int i;

	for (i = 0; i < c->nfit; i++)
		fprintf(fp, "%s%g", i ? "," : "", c->fit[i]);
}

/* ---- tables for plotting ------------------------------------------------------ */

static void
print_curves(FILE *fp, const flop_plan *p, const flop_result *r, int nr)
{
	int i, j;

	fprintf(fp, "sample\tfit\tgamma\tL\ta\tb\n");
	for (i = 0; i < nr; i++) {
		const flop_curve *c = &r[i].curve;
		double g, lab[3];
		long k, n = (long)ceil((c->hi - c->lo) / p->curve_step - 1e-9);

		if (i == 0 || r[i - 1].s != r[i].s)
			for (j = 0; j < r[i].s->n; j++) {
				const flop_reading *x = &r[i].s->r[j];

				fprintf(fp, "%s\treading\t%g\t%.4f\t%.4f\t%.4f\n", r[i].s->name,
					x->aspecular, x->lab[0], x->lab[1], x->lab[2]);
			}
		for (k = 0; k <= n; k++) {
			g = k == n ? c->hi : c->lo + k * p->curve_step;
			flop_eval(c, g, lab);
			fprintf(fp, "%s\t%s\t%.6g\t%.6f\t%.6f\t%.6f\n", r[i].s->name,
				flop_kind_name(c->kind), g, lab[0], lab[1], lab[2]);
		}
	}
}

/* The BRDF in the plane of incidence: light at -theta, view at every
 * degree from -89 (source side) to 89 (specular side). */
static void
print_polar(FILE *fp, const flop_plan *p, const flop_result *r, int nr)
{
	double t = p->polar_theta * NUM_DEGREE;
	vec3 l = v3(-sin(t), 0, cos(t));
	int i, d;

	fprintf(fp, "sample\tfit\tview\tr\tg\tb\tfirst_surface\tmirror\n");
	for (i = 0; i < nr; i++)
		for (d = -89; d <= 89; d++) {
			double a = d * NUM_DEGREE, rho[3], fs = 0, m = 0;
			vec3 v = v3(sin(a), 0, cos(a));

			if (p->coat != FLOP_COAT_NONE) {
				coat_eval(&r[i].co, l, v, rho);
				fs = coat_fs_eval(&r[i].co, l, v);
				m = coat_mirror(&r[i].co, v.z);
			} else
				flop_base_eval(&r[i].base, l, v, rho);
			fprintf(fp, "%s\t%s\t%d\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\n",
				r[i].s->name, flop_kind_name(r[i].curve.kind), d, rho[0],
				rho[1], rho[2], fs, d == (int)lround(p->polar_theta) ? m : 0.0);
		}
}

/* The material's albedo, and the scaling that kept it at most 1. */
void
flop_report_energy(FILE *fp, const char *lead, const flop_result *x)
{
	fprintf(fp, "%salbedo at most %.4f at %g degree incidence", lead,
		x->energy.max, x->energy.theta);
	if (x->energy.scale < 1)
		fprintf(fp, "; the base is scaled by %.4f, without which it would be "
			"%.4f at %g degrees", x->energy.scale, x->energy.max_before,
			x->energy.theta_before);
	fprintf(fp, "\n");
}

/* ---- Radiance materials --------------------------------------------------------- */

/* A sample name as one Radiance word, by the writers' rule. */
void
flop_report_material_name(const flop_plan *p, const flop_result *r,
	char *out, size_t size)
{
	radw_word_make(p->name != NULL ? p->name : r->s->name, out, size);
}

/* One material a result, each after comments that say how it was made. */
static int
write_rad(FILE *fp, const flop_plan *p, const flop_result *r, int nr,
	const char *source, err_rec *e)
{
	static const char *const base_form[] = { "added as read (sum)",
		"seen through the coat", "bare, put under the coat" };
	int i, rc = ERR_OK;

	for (i = 0; i < nr && rc == ERR_OK; i++) {
		const flop_result *x = &r[i];
		char name[FLOP_NAME_MAX];

		flop_report_material_name(p, x, name, sizeof name);
		fprintf(fp, "%s# %s: sample '%s' (%s:%ld), %s through ",
			i ? "\n" : "", source, x->s->name, x->s->file, x->s->line,
			x->curve.kind == FLOP_PCHIP ? "monotone cubic in ln g" :
			x->curve.kind == FLOP_LNGAMMA ? "quadratic in ln g" :
			"quadratic in g");
		print_angles(fp, &x->curve);
		fprintf(fp, "\n# base coat: %s primaries, %s white, %s "
			"normalisation (C_max %.6g)\n", p->primaries, p->white,
			p->norm == FLOP_NORM_PEAK ? "peak" : "white", x->base.cmax);
		if (p->coat == FLOP_COAT_MIRROR)
			fprintf(fp, "# clear coat: index %g, smooth (Fresnel mirror), "
				"20 deg gloss %.2f; base %s\n", p->ior, p->coat_gloss,
				base_form[p->ss]);
		else if (p->coat == FLOP_COAT_GLOSSY)
			fprintf(fp, "# clear coat: index %g, ward-gmd first surface, "
				"alpha %.6g, 20 deg gloss %.2f; base %s\n", p->ior, p->alpha,
				p->coat_gloss, base_form[p->ss]);
		fprintf(fp, "# albedo at most %.4f (at %g deg incidence)",
			x->energy.max, x->energy.theta);
		if (x->energy.scale < 1)
			fprintf(fp, "; base scaled by %.4f: %.4f at %g deg before",
				x->energy.scale, x->energy.max_before, x->energy.theta_before);
		fprintf(fp, "\n# diffuse part (front diffuse reals) %.6g %.6g %.6g: "
			"%.4g of the base's albedo, direct light exact to %g deg\n",
			x->base.diffuse[0], x->base.diffuse[1], x->base.diffuse[2],
			x->split.share, x->split.theta);
		fprintf(fp, "# needs %s on RAYPATH\n", COAT_CAL_FILE);
		rc = coat_write_rad(fp, name, &x->base, p->coat != FLOP_COAT_NONE ?
			&x->co : NULL, e);
	}
	return rc;
}

static void
print_tsv(FILE *fp, const flop_result *r, int nr)
{
	static const char ch[3] = { 'L', 'a', 'b' };
	double ang[FLOP_MAX_ANGLES];
	int na = flop_plan_holdout_angles(r, nr, ang), i, j, k;

	fprintf(fp, "sample\tfile\tillum\tfit\tangles");
	for (k = 0; k < 3; k++)
		fprintf(fp, "\t%c_c0\t%c_c1\t%c_c2", ch[k], ch[k], ch[k]);
	for (k = 0; k < 3; k++)
		fprintf(fp, "\t%c_hold", ch[k]);
	fprintf(fp, "\tflop_index\tfi_from\tholdout_by\tholdouts\tdE00_mean\tdE76_mean"
		"\tdE00_max");
	for (j = 0; j < na; j++)
		fprintf(fp, "\tdE00@%g\tdE76@%g", ang[j], ang[j]);
	fprintf(fp, "\tcmax\tclamped\trgb_min\talbedo_max\talbedo_at\tbase_scale\n");
	for (i = 0; i < nr; i++) {
		const flop_result *x = &r[i];

		fprintf(fp, "%s\t%s\t%g\t%s\t", x->s->name, x->s->file,
			x->s->illumination, flop_kind_name(x->curve.kind));
		print_angles(fp, &x->curve);
		for (k = 0; k < 3; k++)
			if (x->curve.kind == FLOP_PCHIP)    /* no coefficients */
				fprintf(fp, "\t-\t-\t-");
			else
				fprintf(fp, "\t%.12g\t%.12g\t%.12g", x->curve.coef[k][0],
					x->curve.coef[k][1], x->curve.coef[k][2]);
		for (k = 0; k < 3; k++)
			if (x->curve.held[k])
				fprintf(fp, "\t%.4f", x->curve.hold[k]);
			else
				fprintf(fp, "\t-");
		fprintf(fp, "\t%.4f\t%s\t%s\t%d", x->fi, x->fi_measured ? "measured"
			: "fit", x->loo ? "loo" : "rest", x->hold.n);
		if (x->hold.n > 0)
			fprintf(fp, "\t%.4f\t%.4f\t%.4f", x->hold.mean00, x->hold.mean76,
				x->hold.max00);
		else
			fprintf(fp, "\t-\t-\t-");
		for (j = 0; j < na; j++) {
			for (k = 0; k < x->hold.n && x->hold.angle[k] != ang[j]; k++)
				;
			if (k < x->hold.n)
				fprintf(fp, "\t%.4f\t%.4f", x->hold.de00[k], x->hold.de76[k]);
			else
				fprintf(fp, "\t-\t-");
		}
		fprintf(fp, "\t%.6g\t%.4f\t%.6g\t%.4f\t%g\t%.4f\n", x->base.cmax,
			x->base.clamped, x->base.rgb_min, x->energy.max, x->energy.theta,
			x->energy.scale);
	}
}

/* Pooled hold-out errors of one interpolant at one angle (every angle
 * when all is set): mean, p95 and maximum of both differences. */
static int
summary_row(FILE *fp, const flop_result *r, int nr, enum flop_kind kind,
	double angle, int all, err_rec *e)
{
	double *d00, *d76, st[6];
	int i, k, n = 0, rc = ERR_OK;

	d00 = calloc((size_t)(nr + 1) * FLOP_MAX_ANGLES, sizeof *d00);
	d76 = calloc((size_t)(nr + 1) * FLOP_MAX_ANGLES, sizeof *d76);
	if (d00 == NULL || d76 == NULL)
		rc = err_set(e, ERR_NOMEM, "out of memory");
	for (i = 0; i < nr && rc == ERR_OK; i++)
		for (k = 0; k < r[i].hold.n; k++)
			if (r[i].curve.kind == kind &&
			    (all || r[i].hold.angle[k] == angle)) {
				d00[n] = r[i].hold.de00[k];
				d76[n++] = r[i].hold.de76[k];
			}
	if (rc == ERR_OK && (flop_stats(d00, n, &st[0], &st[1], &st[2])
	    != ERR_OK || flop_stats(d76, n, &st[3], &st[4], &st[5]) != ERR_OK))
		rc = err_set(e, ERR_NOMEM, "out of memory");
	if (rc == ERR_OK && n > 0) {
		fprintf(fp, "%s\t", flop_kind_name(kind));
		if (all)
			fprintf(fp, "all");
		else
			fprintf(fp, "%g", angle);
		fprintf(fp, "\t%d", n);
		for (k = 0; k < 6; k++)
			fprintf(fp, "\t%.4f", st[k]);
		fprintf(fp, "\n");
	}
	free(d00);
	free(d76);
	return rc;
}

static int
print_summary(FILE *fp, const flop_plan *p, const flop_result *r, int nr,
	err_rec *e)
{
	double ang[FLOP_MAX_ANGLES];
	int na = flop_plan_holdout_angles(r, nr, ang), kind, j, rc = ERR_OK;

	fprintf(fp, "fit\tangle\tn\tdE00_mean\tdE00_p95\tdE00_max\tdE76_mean"
		"\tdE76_p95\tdE76_max\n");
	for (kind = 0; kind < p->nkinds && rc == ERR_OK; kind++) {
		for (j = 0; j < na && rc == ERR_OK; j++)
			rc = summary_row(fp, r, nr, p->kinds[kind], ang[j], 0, e);
		if (rc == ERR_OK)
			rc = summary_row(fp, r, nr, p->kinds[kind], 0, 1, e);
	}
	return rc;
}

static void
print_human(FILE *fp, const flop_plan *p, const flop_result *r, int nr)
{
	static const char *const ch[3] = { "L*", "a*", "b*" };
	int i, j, k;

	for (i = 0; i < nr; i++) {
		const flop_result *x = &r[i];
		const flop_curve *c = &x->curve;
		const char *u = c->kind == FLOP_LNGAMMA ? "u" : "g";

		if (i == 0 || r[i - 1].s != x->s) {
			if (i > 0)
				fprintf(fp, "\n");
			fprintf(fp, "%s (%s:%ld), %g degree illumination, angles",
				x->s->name, x->s->file, x->s->line, x->s->illumination);
			for (j = 0; j < x->s->n; j++)
				fprintf(fp, " %g", x->s->r[j].aspecular);
			fprintf(fp, "\n  flop index %.2f (%s)\n", x->fi, x->fi_measured ?
				"measured at 15/45/110" : "from the fit: a reading at "
				"15, 45 or 110 is missing");
		}
		fprintf(fp, "  %s, fitted at ", c->kind == FLOP_PCHIP ? "monotone cubic "
			"in u = ln g (pchip)" : c->kind == FLOP_LNGAMMA ?
			"quadratic in u = ln g" : "quadratic in g (the paper's)");
		print_angles(fp, c);
		fprintf(fp, " (g in degrees)\n");
		for (k = 0; k < 3 && c->kind == FLOP_PCHIP; k++) {
			fprintf(fp, "    %s through the readings, slopes d%s/du", ch[k], ch[k]);
			for (j = 0; j < c->nfit; j++)
				fprintf(fp, " %.4g", c->knot_d[k][j]);
			fprintf(fp, "\n");
		}
		for (k = 0; k < 3 && c->kind != FLOP_PCHIP; k++) {
			fprintf(fp, "    %s = %.6g %+.6g %s %+.6g %s^2", ch[k], c->coef[k][0],
				c->coef[k][1], u, c->coef[k][2], u);
			if (c->held[k])
				fprintf(fp, ", held beyond g = %.1f", c->hold[k]);
			if (c->nfit > 3)    /* three angles are fitted exactly */
				fprintf(fp, ", rms %.3g", c->rms[k]);
			fprintf(fp, "\n");
		}
		if (x->hold.n > 0) {
			fprintf(fp, "    hold-out dE00%s:", x->loo ? " (leave one out)" : "");
			for (j = 0; j < x->hold.n; j++)
				fprintf(fp, " %g: %.2f", x->hold.angle[j], x->hold.de00[j]);
			fprintf(fp, "; mean %.2f (dE*ab mean %.2f)\n", x->hold.mean00,
				x->hold.mean76);
		} else
			fprintf(fp, "    no hold-out angle: every positive angle was fitted\n");
		fprintf(fp, "    base coat (%s, %s, %s): C_max %.4g", p->primaries, p->white,
			p->norm == FLOP_NORM_PEAK ? "peak" : "white", x->base.cmax);
		if (p->norm == FLOP_NORM_PEAK)
			fprintf(fp, " at g = %.1f", x->base.cmax_gamma);
		if (x->base.clamped > 0 || x->base.rgb_min < 0)
			fprintf(fp, "; out of gamut on %.0f%% of the range, negative channels "
				"clamped to 0 (lowest %.4g at g = %.1f)\n",
				100 * x->base.clamped, x->base.rgb_min,
				x->base.rgb_min_gamma);
		else
			fprintf(fp, "; in gamut\n");
		flop_report_energy(fp, "    ", x);
	}
}

int
flop_report_write(FILE *fp, const flop_plan *p, const flop_result *r, int n,
	const char *source, err_rec *e)
{
	int rc = ERR_OK;

	switch (p->output) {
	case FLOP_OUT_TABLE:
		print_tsv(fp, r, n);
		break;
	case FLOP_OUT_HUMAN:
		print_human(fp, p, r, n);
		break;
	case FLOP_OUT_SUMMARY:
		rc = print_summary(fp, p, r, n, e);
		break;
	case FLOP_OUT_CURVES:
		print_curves(fp, p, r, n);
		break;
	case FLOP_OUT_POLAR:
		print_polar(fp, p, r, n);
		break;
	case FLOP_OUT_RAD:
		rc = write_rad(fp, p, r, n, source, e);
		break;
	}
	if (rc == ERR_OK && ferror(fp))
		rc = err_set_errno(e, "cannot write", "the report");
	return rc;
}
