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
#include "export/export.h"
#include "fit/fit.h"
#include "matread/mread.h"
#include "radout/radw.h"
#include "tool.h"

static const char *prog = "glossfit";
/* the model unless -m names one (-format picks the renderer's) */
static const char default_model[] = "ward-gmd";

typedef struct options {
	tool_material tm, like;
	tool_material *cur;     /* what the material options set */
	int have_like, list;
	const char *like_file;  /* -like FILE: the reference read from it */
	int format;             /* enum export_format of -o */
	fit_request rq;         /* targets, quantities and ranges */
	const char *match_list, *report_list;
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
	return fit_request_target(o->dest, arg[0], arg[1], arg[2], e);
}

/* -range q lo hi */
static int
opt_range(const tool_opt *o, char **arg, err_rec *e)
{
	return fit_request_range(o->dest, arg[0], arg[1], arg[2], arg[3], e);
}

/* -u ux uy uz: a direction, so not 0 */
static int
opt_u(const tool_opt *o, char **arg, err_rec *e)
{
	double *u = o->dest;
	int k, rc;

	for (k = 0; k < 3; k++)
		if ((rc = parse_real(arg[1 + k], arg[0], -1e6, 1e6, &u[k],
		    e)) != ERR_OK)
			return rc;
	if (u[0] == 0.0 && u[1] == 0.0 && u[2] == 0.0)
		return err_set(e, ERR_INPUT, "-u: the direction 0 0 0 has no "
		    "length");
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
	if (brdf_find(arg[1]) == NULL && strchr(arg[1], '.') != NULL)
		op->like_file = arg[1];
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
		  .dest = &op->rq, .metavar = "id value", .help = "A target: the "
		  "reading of instrument id (repeatable)." },
		{ .name = "-fit", .kind = TOOL_STRING, .dest = &op->rq.fit_list,
		  .metavar = "q,...", .help = "The quantities to solve for "
		  "(spec, rough or parameter names; default: rough for one "
		  "target, spec and rough for two)." },
		{ .name = "-range", .kind = TOOL_CALL, .nval = 3, .fn = opt_range,
		  .dest = &op->rq, .metavar = "q lo hi", .help = "Search a fitted "
		  "quantity between lo and hi." },
		{ .name = "-like", .kind = TOOL_CALL, .nval = 1, .fn = opt_like,
		  .dest = op, .metavar = "model|file", .help = "Targets from the "
		  "readings of a reference material: of this model, described by "
		  "the material options after -like, or read from the file "
		  "(as glossmeter file reads it)." },
		{ .name = "-match", .kind = TOOL_STRING, .dest = &op->match_list,
		  .metavar = "id,...", .help = "The instruments -like matches "
		  "(default d523-60, or d523-20,d523-60 for two quantities)." },
		{ .name = "-i", .kind = TOOL_STRING, .dest = &op->report_list,
		  .metavar = "id,...", .help = "Also report these instruments' "
		  "readings (without targets: d523-20,d523-60,d523-85)." },
		{ .name = "-tol", .kind = TOOL_REAL, .nval = 1, .lo = 1e-6,
		  .hi = 10.0, .dest = &op->fo.tol, .metavar = "tol",
		  .help = "Tolerance of the fitted readings in their units." },
		{ .name = "-format", .kind = TOOL_CHOICE, .dest = &op->format,
		  .choices = export_format_names, .metavar =
		  "radiance|gltf|mitsuba|pbrt", .help = "The renderer -o writes "
		  "for, fitted with its own model (default radiance)." },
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
		{ .name = "-u", .kind = TOOL_CALL, .nval = 3, .numbers = 1,
		  .fn = opt_u, .dest = op->u, .metavar = "ux uy uz",
		  .help = "The u direction of an anisotropic material (default 1 "
		  "0 0)." },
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

/* What the files of a run are written from. */
typedef struct run {
	const options *op;
	const fit_summary *sum;
	int argc;
	char **argv;
} run;

/* The material, after comments: the command, the readings. */
static int
material(FILE *fp, const run *r, err_rec *e)
{
	char *cmd = tool_command_line(prog, r->argc, r->argv), buf[256];
	int k, rc;

	if (cmd == NULL)
		return err_set(e, ERR_NOMEM, "out of memory");
	if (r->op->format != EXPORT_RADIANCE) {
		rc = export_write_fit(fp, r->op->format, r->sum, &r->op->fo,
		    r->op->name ? r->op->name : "material", cmd, e);
		free(cmd);
		return rc;
	}
	rc = radw_comment(fp, cmd, e);
	free(cmd);
	for (k = 0; rc == ERR_OK && k < r->sum->n; k++) {
		fit_summary_line(r->sum, k, &r->op->fo, buf, sizeof buf);
		rc = radw_comment(fp, buf, e);
	}
	if (rc == ERR_OK)
		rc = radw_brdf_material(fp, &r->sum->material, r->op->name ?
		    r->op->name : "material", r->op->u, e);
	return rc;
}

/* The regions of the first reported reading. */
static int
regions(FILE *fp, const run *r, err_rec *e)
{
	return fit_write_regions(fp, &r->sum->material, r->sum->ins[0],
	    &r->op->fo, e);
}

static int
inner_regions(FILE *fp, const run *r, err_rec *e)
{
	return fit_write_inner_regions(fp, &r->sum->material, r->sum->ins[0],
	    &r->op->fo, r->op->inner_at, e);
}

/* Write path (when given) in the run's batch through write; nothing
 * lands until the batch is committed. */
static int
write_file(afile_batch *outs, const char *path, const run *r,
	int (*write)(FILE *, const run *, err_rec *), err_rec *e)
{
	afile *af;

	if (path == NULL)
		return ERR_OK;
	if ((af = afile_batch_open(outs, path, e)) == NULL)
		return e->code;
	return write(af->fp, r, e);
}

/* ---- main ------------------------------------------------------------- */

/* The materials and instruments of the options, then the fit. */
static int
fit(options *op, fit_summary *sum, err_rec *e)
{
	const meter_instrument *report[FIT_MAX_REPORT];
	brdf_inst b, ref;
	mread_mat *mm = NULL;
	int rc;

	if ((rc = tool_material_make(&op->tm, &b, e)) != ERR_OK ||
	    (op->match_list != NULL && (rc = tool_instruments("-match",
	    op->match_list, 0, op->rq.match, FIT_MAX_FREE, &op->rq.nmatch,
	    e)) != ERR_OK) ||
	    (op->report_list != NULL && (rc = tool_instruments("-i",
	    op->report_list, 0, report, FIT_MAX_REPORT - op->rq.nt,
	    &op->rq.nreport, e)) != ERR_OK))
		return rc;
	if (op->report_list != NULL)
		op->rq.report = report;
	if (op->have_like) {
		inherit(&op->tm, &op->like);
		rc = op->like_file != NULL ? mread_like(op->like_file,
		    tool_raypath(), op->fo.meter.weighting, &mm, &ref, e) :
		    tool_material_make(&op->like, &ref, e);
		if (rc != ERR_OK)
			return rc;
		op->rq.like = &ref;
	}
	rc = fit_run(&b, &op->rq, &op->fo, sum, e);
	/* a function material's evaluation failure voids its readings */
	if (rc == ERR_OK && mm != NULL)
		rc = mread_check(mm, e);
	mread_free(mm);
	return rc;
}

static int
glossfit_main(int argc, char **argv)
{
	/* static: the signal handler reads it until exit */
	static afile_batch outs;
	static fit_summary sum;
	options op;
	run r = { &op, &sum, argc, argv };
	int rc;
	err_rec e;

	memset(&op, 0, sizeof op);
	tool_material_init(&op.tm, default_model);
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
	if ((op.format != EXPORT_RADIANCE && export_prepare(op.format,
	    op.tm.model == default_model, &op.tm.model, &op.tm.metal,
	    op.rq.nt + op.have_like, &op.rq.fit_list, &e) != ERR_OK) ||
	    fit(&op, &sum, &e) != ERR_OK)
		return tool_fail(prog, &e);
	/* the material and the regions land together or not at all */
	afile_batch_init(&outs);
	tool_guard_outputs(&outs);
	if (write_file(&outs, op.out, &r, material, &e) != ERR_OK ||
	    write_file(&outs, op.regions, &r, regions, &e) != ERR_OK ||
	    write_file(&outs, op.inner_regions, &r, inner_regions, &e) != ERR_OK) {
		afile_batch_abort(&outs);
		return tool_fail(prog, &e);
	}
	if (afile_batch_commit(&outs, &e) != ERR_OK)
		return tool_fail(prog, &e);
	/* "-o -" puts the material on standard output instead of the table */
	if (op.out != NULL && strcmp(op.out, "-") == 0)
		rc = ERR_OK;
	else if (op.human)
		rc = fit_summary_text(stdout, &sum, &op.fo, &e);
	else
		rc = fit_summary_tsv(stdout, &sum, &e);
	if (rc != ERR_OK)
		return tool_fail(prog, &e);
	return tool_close_stdout(prog);
}

/* -like FILE may evaluate a function material */
int
main(int argc, char **argv)
{
	return tool_run_with_cal_stack(prog, glossfit_main, argc, argv);
}
