/*
 * glossfit -- model parameters from gloss, haze and DOI targets, and the
 * Radiance material that has them.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/afile.h"
#include "base/num.h"
#include "base/parse.h"
#include "fit/fit.h"
#include "radout/radw.h"
#include "tool.h"

static const char *prog = "glossfit";

#define MAX_REPORT 16

typedef struct options {
	tool_material tm, like;
	tool_material *cur;     /* what the material options set */
	int have_like, list;
	fit_target t[FIT_MAX_FREE];
	int nt;
	const char *fit_list, *match_list, *report_list;
	const char *range_q[FIT_MAX_FREE];
	double range[FIT_MAX_FREE][2];
	int nrange;
	fit_opts fo;
	const char *out, *name, *regions, *inner_regions;
	double u[3];
	double inner_at[2];     /* degrees in the outer aperture */
	int human;
} options;

/* -t id value */
static int
opt_target(const tool_opt *o, char **arg, err_rec *e)
{
	options *op = o->dest;
	const meter_instrument *m = meter_instrument_find(arg[1]);

	if (m == NULL)
		return err_set(e, ERR_INPUT, "-t: unknown instrument '%s' (try "
		    "-list)", arg[1]);
	if (op->nt == FIT_MAX_FREE)
		return err_set(e, ERR_INPUT, "at most %d targets", FIT_MAX_FREE);
	op->t[op->nt].ins = m;
	return parse_real(arg[2], arg[0], -1e9, 1e9, &op->t[op->nt++].value, e);
}

/* -range q lo hi */
static int
opt_range(const tool_opt *o, char **arg, err_rec *e)
{
	options *op = o->dest;
	int rc;

	if (op->nrange == FIT_MAX_FREE)
		return err_set(e, ERR_INPUT, "at most %d -range options",
		    FIT_MAX_FREE);
	op->range_q[op->nrange] = arg[1];
	if ((rc = parse_real(arg[2], arg[0], -1e300, 1e300,
	    &op->range[op->nrange][0], e)) != ERR_OK ||
	    (rc = parse_real(arg[3], arg[0], -1e300, 1e300,
	    &op->range[op->nrange][1], e)) != ERR_OK)
		return rc;
	op->nrange++;
	return ERR_OK;
}

/* -like model: the material options after it describe the reference */
static int
opt_like(const tool_opt *o, char **arg, err_rec *e)
{
	options *op = o->dest;

	if (op->have_like)
		return err_set(e, ERR_INPUT, "-like given twice");
	tool_material_init(&op->like, arg[1]);
	op->have_like = 1;
	op->cur = &op->like;
	return ERR_OK;
}

/* 0 to go on, TOOL_DONE after the help, or an exit status. */
static int
parse_args(int argc, char **argv, options *op)
{
	const char *const weights[] = { "srgb", "radiance", NULL };
	const int weight_values[] = { BRDF_WEIGHT_SRGB, BRDF_WEIGHT_RADIANCE };
	tool_opt mat[TOOL_MATERIAL_OPTS + 1], opts[] = {
		{ .name = "-t", .kind = TOOL_CALL, .nval = 2, .fn = opt_target,
		  .dest = op, .metavar = "id value", .help = "A target: the "
		  "reading of instrument id (repeatable)." },
		{ .name = "-fit", .kind = TOOL_STRING, .dest = &op->fit_list,
		  .metavar = "q,...", .help = "The quantities to solve for "
		  "(spec, rough or parameter names; default: rough for one "
		  "target, spec and rough for two)." },
		{ .name = "-range", .kind = TOOL_CALL, .nval = 3, .fn = opt_range,
		  .dest = op, .metavar = "q lo hi", .help = "Search a fitted "
		  "quantity between lo and hi." },
		{ .name = "-like", .kind = TOOL_CALL, .nval = 1, .fn = opt_like,
		  .dest = op, .metavar = "model", .help = "Targets from the "
		  "readings of a reference material of this model, described by "
		  "the material options after -like." },
		{ .name = "-match", .kind = TOOL_STRING, .dest = &op->match_list,
		  .metavar = "id,...", .help = "The instruments -like matches "
		  "(default d523-60, or d523-20,d523-60 for two quantities)." },
		{ .name = "-i", .kind = TOOL_STRING, .dest = &op->report_list,
		  .metavar = "id,...", .help = "Also report these instruments' "
		  "readings (without targets: d523-20,d523-60,d523-85)." },
		{ .name = "-tol", .kind = TOOL_REAL, .nval = 1, .lo = 1e-6,
		  .hi = 10.0, .dest = &op->fo.tol, .metavar = "tol",
		  .help = "Tolerance of the fitted readings in their units." },
		{ .name = "-F", .kind = TOOL_FLAG,
		  .dest = &op->fo.meter.fresnel_scale, .help = "Fresnel scaling "
		  "of the lobe at each meter angle (no -o with it)." },
		{ .name = "-hsum", .kind = TOOL_FLAG, .dest = &op->fo.meter.haze_sum,
		  .help = "Haze as the sum of its two sides instead of their "
		  "mean." },
		{ .name = "-w", .kind = TOOL_CHOICE, .dest = &op->fo.meter.weighting,
		  .choices = weights, .values = weight_values,
		  .metavar = "srgb|radiance", .help = "Luminance weights of the "
		  "RGB reflectance: sRGB (the default) or Radiance's." },
		{ .name = "-b", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = tool_opt_budget, .dest = &op->fo.meter.max_evals,
		  .metavar = "budget", .help = "Model evaluations allowed per "
		  "reading." },
		{ .name = "-o", .kind = TOOL_STRING, .dest = &op->out,
		  .metavar = "file.rad", .help = "Write the Radiance material to "
		  "the file (- for standard output, instead of the table)." },
		{ .name = "-n", .kind = TOOL_STRING, .dest = &op->name,
		  .metavar = "name", .help = "The material's name (default "
		  "material)." },
		{ .name = "-u", .kind = TOOL_REAL, .nval = 3, .lo = -1e6, .hi = 1e6,
		  .dest = op->u, .metavar = "ux uy uz", .help = "The u direction "
		  "of an anisotropic material (default 1 0 0)." },
		{ .name = "-regions", .kind = TOOL_STRING, .dest = &op->regions,
		  .metavar = "file", .help = "Write the outer integration regions "
		  "of the first reported reading." },
		{ .name = "-inner-regions", .kind = TOOL_STRING,
		  .dest = &op->inner_regions, .metavar = "file", .help = "Write "
		  "the regions of one inner integral (see -inner-at)." },
		{ .name = "-inner-at", .kind = TOOL_REAL, .nval = 2, .lo = -45,
		  .hi = 45, .dest = op->inner_at, .metavar = "x y",
		  .help = "The outer point of -inner-regions, degrees in the "
		  "aperture (default 0 0)." },
		{ .name = "-H", .kind = TOOL_FLAG, .dest = &op->human,
		  .help = "Human-readable layout." },
		{ .name = "-list", .kind = TOOL_FLAG, .dest = &op->list,
		  .help = "List the instruments, and the models with their "
		  "parameters." },
		{ .name = "-e", .kind = TOOL_OLD, .new_name = "-tol" },
		{ .name = NULL }
	};
	const tool_cmd cmd = { .prog = "glossfit", .operands = "",
		.about = "Model parameters from gloss, haze and DOI targets, and "
		"the Radiance material that has them.", .shared = mat,
		.opts = opts };
	char **ops;
	int nops, rc;

	op->cur = &op->tm;
	tool_material_opts(&op->cur, mat);
	if ((rc = tool_parse(&cmd, argc, argv, &ops, &nops)) != 0)
		return rc;
	free(ops);
	if (op->list) {
		tool_list(stdout);
		return TOOL_DONE;
	}
	return 0;
}

/* The reference of -like takes the colour, specularity and -metal given
 * before -like unless it was given its own. */
static void
inherit(const tool_material *from, tool_material *to)
{
	if (from->have_colour && !to->have_colour) {
		memcpy(to->colour, from->colour, sizeof to->colour);
		to->have_colour = 1;
	}
	if (from->have_spec && !to->have_spec) {
		to->spec = from->spec;
		to->have_spec = 1;
	}
	if (from->metal)
		to->metal = 1;
}

/* ---- output ----------------------------------------------------------- */

static int
is_free(const fit_result *r, int which)
{
	int k;

	for (k = 0; k < r->nfree; k++)
		if (r->which[k] == which)
			return k;
	return -1;
}

typedef struct report {
	const meter_instrument *ins[MAX_REPORT];
	double target[MAX_REPORT];     /* NaN when not a target */
	meter_reading r[MAX_REPORT];
	int n;
} report;

static void
print_tsv(const brdf_inst *b, const fit_result *fr, const report *rp,
	long evals)
{
	const brdf_model *m = b->model;
	int k, j;

	printf("model\tspec\tspec_err");
	for (k = 0; k < m->nparams; k++)
		printf("\t%s\t%s_err", m->params[k].name, m->params[k].name);
	for (k = 0; k < rp->n; k++)
		printf("\t%s\t%s_err", rp->ins[k]->column, rp->ins[k]->column);
	printf("\tevals\n");
	printf("%s", m->name);
	for (k = -1; k < m->nparams; k++) {
		double v = k < 0 ? b->spec : b->p[k];

		j = is_free(fr, k < 0 ? FIT_SPEC : k);
		if (j >= 0)
			printf("\t%.9g\t%.3g", v, fr->uncert[j]);
		else
			printf("\t%.9g\t-", v);
	}
	for (k = 0; k < rp->n; k++)
		printf("\t%.6f\t%.3g", rp->r[k].value, rp->r[k].err);
	printf("\t%ld\n", evals);
}

static void
print_human(const brdf_inst *b, const fit_result *fr, const report *rp,
	long evals, long readings, const fit_opts *fo)
{
	const brdf_model *m = b->model;
	int k, j;

	printf("model %s: %s\n", m->name, m->summary);
	printf("colour %g %g %g, %s%s\n\n", b->colour[0], b->colour[1],
	    b->colour[2], b->metal ? "metal" : "plastic",
	    fo->meter.fresnel_scale && !m->has_fresnel ?
	    ", lobe Fresnel-scaled at each meter angle" : "");
	for (k = -1; k < m->nparams; k++) {
		const char *name = k < 0 ? "specularity" : m->params[k].name;
		double v = k < 0 ? b->spec : b->p[k];

		j = is_free(fr, k < 0 ? FIT_SPEC : k);
		if (j >= 0)
			printf("  %-12s %14.9g  +- %-9.2g solved\n", name, v,
			    fr->uncert[j]);
		else
			printf("  %-12s %14.9g\n", name, v);
	}
	printf("\n");
	for (k = 0; k < rp->n; k++) {
		printf("  %-32s %-4s %12.4f  +- %-9.2g", rp->ins[k]->title,
		    rp->ins[k]->column, rp->r[k].value, rp->r[k].err);
		if (!isnan(rp->target[k]))
			printf(" target %g", rp->target[k]);
		printf("\n");
	}
	if (fr->nfree > 0)
		printf("\nreading tolerance %g; uncertainties: the change that "
		    "moves a reading by it\n", fo->tol);
	printf("%ld model evaluations in %ld readings\n", evals, readings);
}

/* Open path in the run's batch and write it through write (the material,
 * the regions); 0 or the exit status after a message.  Nothing lands
 * until the batch is committed. */
static int
write_file(afile_batch *outs, const char *path, const options *op,
	const brdf_inst *b, const report *rp, int argc, char **argv,
	int (*write)(FILE *, const options *, const brdf_inst *,
	const report *, int, char **, err_rec *))
{
	afile *af;
	err_rec e;

	err_clear(&e);
	if ((af = afile_batch_open(outs, path, &e)) == NULL ||
	    write(af->fp, op, b, rp, argc, argv, &e) != ERR_OK)
		return tool_fail(prog, &e);
	return 0;
}

/* The material, after comments: the command, the readings. */
static int
material(FILE *fp, const options *op, const brdf_inst *b, const report *rp,
	int argc, char **argv, err_rec *e)
{
	char *cmd = tool_command_line(prog, argc, argv), buf[256];
	int k, rc;

	if (cmd == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	rc = radw_comment(fp, cmd, e);
	free(cmd);
	for (k = 0; rc == ERR_OK && k < rp->n; k++) {
		snprintf(buf, sizeof buf, "%s%s %.4f", rp->ins[k]->title,
		    rp->ins[k]->kind == METER_HAZE && op->fo.meter.haze_sum ?
		    ", both sides added," : "", rp->r[k].value);
		if (!isnan(rp->target[k]))
			snprintf(buf + strlen(buf), sizeof buf - strlen(buf),
			    " (target %g)", rp->target[k]);
		rc = radw_comment(fp, buf, e);
	}
	if (rc == ERR_OK)
		rc = radw_brdf_material(fp, b, op->name ? op->name : "material",
		    op->u, e);
	return rc;
}

/* The regions of the first reported reading. */
static int
regions(FILE *fp, const options *op, const brdf_inst *b, const report *rp,
	int argc, char **argv, err_rec *e)
{
	(void)argc;
	(void)argv;
	return fit_write_regions(fp, b, rp->ins[0], &op->fo, e);
}

static int
inner_regions(FILE *fp, const options *op, const brdf_inst *b,
	const report *rp, int argc, char **argv, err_rec *e)
{
	(void)argc;
	(void)argv;
	return fit_write_inner_regions(fp, b, rp->ins[0], &op->fo, op->inner_at,
	    e);
}

/* ---- main ------------------------------------------------------------- */

int
main(int argc, char **argv)
{
	/* static: the signal handler reads it until exit */
	static afile_batch outs;
	options op;
	brdf_inst b, ref;
	fit_result fr;
	fit_plan plan;
	report rp;
	const meter_instrument *mi[MAX_REPORT];
	int nm = 0, k, rc;
	long evals = 0, readings = 0;
	err_rec e;

	memset(&op, 0, sizeof op);
	tool_material_init(&op.tm, "ward-gmd");
	fit_opts_init(&op.fo);
	op.u[0] = 1.0;
	rc = parse_args(argc, argv, &op);
	if (rc == TOOL_DONE)
		return tool_close_stdout(prog);
	if (rc != 0)
		return rc;
	err_clear(&e);
	if (op.out != NULL && op.fo.meter.fresnel_scale) {
		fprintf(stderr, "%s: -F measures a lobe scaled by the Fresnel "
		    "factor of each meter angle, which no Radiance material "
		    "has: no -o with -F\n", prog);
		return 1;
	}
	if (tool_material_make(&op.tm, &b, &e) != ERR_OK ||
	    (op.match_list != NULL && tool_instruments("-match", op.match_list,
	    0, mi, FIT_MAX_FREE, &nm, &e) != ERR_OK) ||
	    fit_plan_make(b.model, op.fit_list, op.nt, op.have_like, mi, nm,
	    &plan, &e) != ERR_OK)
		return tool_fail(prog, &e);
	if (op.have_like) {
		inherit(&op.tm, &op.like);
		if (tool_material_make(&op.like, &ref, &e) != ERR_OK ||
		    fit_targets_like(&ref, plan.match, plan.nmatch, &op.fo, op.t,
		    NULL, &e) != ERR_OK)
			return tool_fail(prog, &e);
		op.nt = plan.nmatch;
	}
	for (k = 0; k < op.nrange; k++)
		if (fit_plan_range(&plan, b.model, op.range_q[k], op.range[k][0],
		    op.range[k][1], &op.fo, &e) != ERR_OK)
			return tool_fail(prog, &e);
	memset(&fr, 0, sizeof fr);
	if (plan.nfree > 0) {
		if (fit_solve(&b, op.t, plan.nfree, plan.which, &op.fo, &fr,
		    &e) != ERR_OK)
			return tool_fail(prog, &e);
		b = fr.material;
		evals = fr.evals;
		readings = fr.readings;
	}

	/* the readings to report: the targets, then -i */
	for (rp.n = 0; rp.n < op.nt; rp.n++) {
		rp.ins[rp.n] = op.t[rp.n].ins;
		rp.target[rp.n] = op.t[rp.n].value;
		rp.r[rp.n] = fr.reading[rp.n];
	}
	nm = 0;
	if (op.report_list != NULL)
		rc = tool_instruments("-i", op.report_list, 0, mi,
		    MAX_REPORT - rp.n, &nm, &e);
	else if (rp.n == 0)
		nm = fit_report_default(mi, MAX_REPORT);
	if (rc == ERR_OK)
		rc = fit_report(&b, mi, nm, &op.fo, rp.r + rp.n, &evals, &e);
	if (rc != ERR_OK)
		return tool_fail(prog, &e);
	for (k = 0; k < nm; k++, rp.n++) {
		rp.ins[rp.n] = mi[k];
		rp.target[rp.n] = NUM_NAN;
	}
	readings += nm;
	fr.nfree = plan.nfree;

	/* the material and the regions land together or not at all */
	afile_batch_init(&outs);
	tool_guard_outputs(&outs);
	if ((op.out != NULL && (rc = write_file(&outs, op.out, &op, &b, &rp,
	    argc, argv, material))) ||
	    (op.regions != NULL && (rc = write_file(&outs, op.regions, &op, &b,
	    &rp, argc, argv, regions))) ||
	    (op.inner_regions != NULL && (rc = write_file(&outs,
	    op.inner_regions, &op, &b, &rp, argc, argv, inner_regions)))) {
		afile_batch_abort(&outs);
		return rc;
	}
	if (afile_batch_commit(&outs, &e) != ERR_OK)
		return tool_fail(prog, &e);
	/* "-o -" puts the material on standard output instead of the table */
	if (op.out != NULL && strcmp(op.out, "-") == 0)
		;
	else if (op.human)
		print_human(&b, &fr, &rp, evals, readings, &op.fo);
	else
		print_tsv(&b, &fr, &rp, evals);
	return tool_close_stdout(prog);
}
