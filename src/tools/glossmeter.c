/*
 * glossmeter -- standard gloss, haze and DOI readings of a reflection
 * model, integrated through the instruments' apertures.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/afile.h"
#include "base/num.h"
#include "base/parse.h"
#include "fit/fit.h"
#include "matread/mread.h"
#include "report/report.h"
#include "meter/meter.h"
#include "tool.h"

static const char *prog = "glossmeter";

/* Read every selected instrument and print a row for each; with mm, a
 * failed evaluation of its function stops the table. */
static int
print_readings(FILE *fp, const report_sel *sel, const brdf_inst *b,
	mread_mat *mm, const meter_opts *o, int human, int *unconverged)
{
	meter_work w;
	err_rec e;
	int i, rc;

	meter_work_init(&w);
	err_clear(&e);
	rc = report_header(fp, o, human, &e);
	for (i = 0; rc == ERR_OK && i < sel->n; i++) {
		const meter_instrument *m = &sel->ins[i];
		meter_reading r;

		if ((rc = meter_read(m, &m->geom, b, o, &w, &r, &e)) != ERR_OK ||
		    (mm != NULL && (rc = mread_check(mm, &e)) != ERR_OK))
			break;
		if (r.status != METER_CONVERGED) {
			fprintf(stderr, "%s: %s: %s\n", prog, m->id, r.note);
			*unconverged = 1;
		}
		rc = report_row(fp, m, &r, b, o, human, &e);
	}
	meter_work_free(&w);
	return rc != ERR_OK ? tool_fail(prog, &e) : 0;
}

typedef struct sweep {
	const char *param;
	double lo, hi;
	long n;
	int scale;              /* 0 model default, 1 linear, 2 log */
} sweep;

static int
print_sweep(FILE *fp, const report_sel *sel, const brdf_inst *base,
	const sweep *sw, const meter_opts *o, int *unconverged)
{
	meter_work w;
	err_rec e;
	long k;
	int rc = 0, which, log_scale, i;

	err_clear(&e);
	if (report_sweep_plan(base, sw->param, sw->lo, sw->hi, sw->scale,
	    &which, &log_scale, &e) != ERR_OK ||
	    report_sweep_header(fp, sw->param, sel, &e) != ERR_OK)
		return tool_fail(prog, &e);
	meter_work_init(&w);
	for (k = 0; k < sw->n && rc == 0; k++) {
		double v = report_sweep_value(sw->lo, sw->hi, sw->n, k, log_scale);
		brdf_inst b = *base;

		err_clear(&e);
		if ((rc = fit_set(&b, which, v, &e)) != ERR_OK)
			break;
		fprintf(fp, "%.9g", v);
		for (i = 0; i < sel->n; i++) {
			meter_reading r;

			rc = meter_read(&sel->ins[i], &sel->ins[i].geom, &b, o,
			    &w, &r, &e);
			if (rc != ERR_OK)
				break;
			if (r.status != METER_CONVERGED) {
				fprintf(stderr, "%s: %s at %s = %g: %s\n", prog,
				    sel->ins[i].id, sw->param, v, r.note);
				*unconverged = 1;
			}
			report_sweep_cell(fp, &r);
		}
		fprintf(fp, "\n");
	}
	meter_work_free(&w);
	return rc != ERR_OK ? tool_fail(prog, &e) : 0;
}

/* -sweep param lo hi n */
static int
opt_sweep(const tool_opt *o, char **arg, err_rec *e)
{
	sweep *sw = o->dest;
	double v;
	int rc;

	sw->param = arg[1];
	if ((rc = parse_real(arg[2], arg[0], -1e300, 1e300, &sw->lo, e)) ||
	    (rc = parse_real(arg[3], arg[0], -1e300, 1e300, &sw->hi, e)) ||
	    (rc = parse_real(arg[4], arg[0], 1.0, 100000.0, &v, e)))
		return rc;
	if (v != floor(v))
		return err_set(e, ERR_INPUT, "-sweep: the step count %g is not a "
		    "whole number", v);
	sw->n = (long)v;
	return ERR_OK;
}

/* -o file; a number is the old -o offset, refused rather than read as a
 * file name */
static int
opt_output(const tool_opt *o, char **arg, err_rec *e)
{
	double v;
	err_rec scratch;

	err_clear(&scratch);
	if (parse_real(arg[1], arg[0], -1e300, 1e300, &v, &scratch) == ERR_OK)
		return err_set(e, ERR_INPUT, "-o is the output file; the aspecular "
		    "offset is -offset %s", arg[1]);
	*(const char **)o->dest = arg[1];
	return ERR_OK;
}

static int
glossmeter_main(int argc, char **argv)
{
	tool_material tm, *cur = &tm;
	report_geom go;
	meter_opts o;
	report_sel sel;
	sweep sw;
	brdf_inst b;
	mread_mat *mm = NULL;
	const char *ilist = NULL, *out = "-";
	afile af;
	const char *const weights[] = { "srgb", "radiance", NULL };
	const int weight_values[] = { BRDF_WEIGHT_SRGB, BRDF_WEIGHT_RADIANCE };
	char **ops;
	const meter_instrument *mi[REPORT_MAX_INSTR];
	int nops, nmi = 0, human = 0, do_sweep = 0, list = 0, unconverged = 0,
	    rc;
	err_rec e;
	tool_opt mat[TOOL_MATERIAL_OPTS + 1], opts[] = {
		{ .name = "-i", .kind = TOOL_STRING, .dest = &ilist,
		  .metavar = "id,...", .help = "Instruments to read, comma "
		  "separated (default: all)." },
		{ .name = "-F", .kind = TOOL_FLAG, .dest = &o.fresnel_scale,
		  .help = "Fresnel scaling: multiply the lobe of a model without a "
		  "Fresnel term by F(standard, meter angle)." },
		{ .name = "-rtol", .kind = TOOL_REAL, .nval = 1, .lo = 1e-13,
		  .hi = 0.1, .dest = &o.rel_tol, .metavar = "reltol",
		  .help = "Relative tolerance of each reading." },
		{ .name = "-atol", .kind = TOOL_REAL, .nval = 1, .lo = 0, .hi = 100,
		  .dest = &o.abs_tol, .metavar = "abstol",
		  .help = "Absolute tolerance in gloss units." },
		{ .name = "-b", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = tool_opt_budget, .dest = &o.max_evals,
		  .metavar = "budget", .help = "Model evaluations allowed per "
		  "reading (default 2e6, more below -rtol 1e-5)." },
		{ .name = "-w", .kind = TOOL_CHOICE, .dest = &o.weighting,
		  .choices = weights, .values = weight_values,
		  .metavar = "srgb|radiance", .help = "Luminance weights of the "
		  "RGB reflectance: sRGB (the default) or Radiance's." },
		{ .name = "-sides", .kind = TOOL_FLAG, .dest = &o.sides,
		  .help = "Also print each side of haze and DOI readings." },
		{ .name = "-hsum", .kind = TOOL_FLAG, .dest = &o.haze_sum,
		  .help = "Report haze as the sum of its two sides instead of "
		  "their mean." },
		{ .name = "-g", .kind = TOOL_REAL, .nval = 1, .lo = -1e9,
		  .hi = 1e9, .dest = &go.theta, .seen = &go.have_theta,
		  .metavar = "angle", .help = "Specular angle in degrees." },
		{ .name = "-S", .kind = TOOL_REAL, .nval = 2, .lo = -1e9,
		  .hi = 1e9, .dest = go.src, .seen = &go.have_src,
		  .metavar = "par perp", .help = "Source aperture, full widths in "
		  "degrees." },
		{ .name = "-R", .kind = TOOL_REAL, .nval = 2, .lo = -1e9,
		  .hi = 1e9, .dest = go.rec, .seen = &go.have_rec,
		  .metavar = "par perp", .help = "Receptor aperture, full widths "
		  "in degrees." },
		{ .name = "-offset", .kind = TOOL_REAL, .nval = 1, .lo = -1e9,
		  .hi = 1e9, .dest = &go.offset, .seen = &go.have_offset,
		  .metavar = "offset", .help = "Aspecular offset of the side "
		  "receptors in degrees." },
		{ .name = "-std", .kind = TOOL_REAL, .nval = 1, .lo = -1e9,
		  .hi = 1e9, .dest = &go.std_ior, .seen = &go.have_std,
		  .metavar = "index", .help = "Refractive index of the "
		  "standard." },
		{ .name = "-rot", .kind = TOOL_REAL, .nval = 1, .lo = -360,
		  .hi = 360, .dest = &go.rotation, .seen = &go.have_rot,
		  .metavar = "deg", .help = "Rotation of the sample about its "
		  "normal (anisotropic models)." },
		{ .name = "-tilt", .kind = TOOL_REAL, .nval = 1, .lo = -1e9,
		  .hi = 1e9, .dest = &go.tilt, .seen = &go.have_tilt,
		  .metavar = "deg", .help = "Tilt of the sample in the plane of "
		  "incidence, as of one not lying flat: the apertures stay "
		  "put and the standard level." },
		{ .name = "-sweep", .kind = TOOL_CALL, .nval = 4, .fn = opt_sweep,
		  .dest = &sw, .seen = &do_sweep, .metavar = "param lo hi n",
		  .help = "Readings against param (spec, rough or a parameter "
		  "name) at n values from lo to hi." },
		{ .name = "-lin", .kind = TOOL_FLAG, .dest = &sw.scale, .ival = 1,
		  .help = "Linear spacing of the sweep." },
		{ .name = "-log", .kind = TOOL_FLAG, .dest = &sw.scale, .ival = 2,
		  .help = "Logarithmic spacing of the sweep (the default for "
		  "roughness-like parameters)." },
		{ .name = "-H", .kind = TOOL_FLAG, .dest = &human,
		  .help = "Human-readable layout." },
		{ .name = "-list", .kind = TOOL_FLAG, .dest = &list,
		  .help = "List the instruments, and the models with their "
		  "parameters." },
		{ .name = "-o", .kind = TOOL_CALL, .nval = 1, .fn = opt_output,
		  .dest = &out, .metavar = "file", .help = "Write the readings to "
		  "the file (default: standard output)." },
		{ .name = "-t", .kind = TOOL_OLD, .new_name = "-rtol" },
		{ .name = "-a", .kind = TOOL_OLD, .new_name = "-atol" },
		{ .name = NULL }
	};
	const tool_cmd cmd = { .prog = "glossmeter",
		.operands = "[file [material]]", .max_ops = 2,
		.about = "Standard gloss, haze and DOI readings of a reflection "
		"model, integrated through the instruments' apertures.",
		.shared = mat, .opts = opts, .more = "Geometry options reshape "
		"every selected instrument (d4039 takes only -std, -rot and "
		"-tilt); given without -i, they select custom." };

	tool_material_init(&tm, "ward-gmd");
	memset(&go, 0, sizeof go);
	memset(&sw, 0, sizeof sw);
	meter_opts_init(&o);
	tool_material_opts(&cur, mat);
	rc = tool_parse(&cmd, argc, argv, &ops, &nops);
	if (rc == TOOL_DONE)
		return tool_close_stdout(prog);
	if (rc != 0)
		return rc;
	if (list) {
		free(ops);
		tool_list(stdout);
		return tool_close_stdout(prog);
	}
	go.offset = fabs(go.offset);
	err_clear(&e);
	if (nops > 0 && (do_sweep || strcmp(tm.model, "ward-gmd") != 0 ||
	    tm.have_colour || tm.have_spec || tm.have_rough ||
	    tm.have_rough_y || tm.npset || tm.metal)) {
		fprintf(stderr, "%s: %s: the material comes from the file; %s "
		    "options describe a model of their own\n", prog, ops[0],
		    do_sweep ? "-sweep varies a model's parameter: the sweep and "
		    "material" : "material");
		free(ops);
		return 1;
	}
	if (nops > 0) {
		mread_opts mo;

		mread_opts_init(&mo);
		mo.raypath = tool_raypath();
		mo.weighting = o.weighting;
		rc = mread_load(ops[0], nops > 1 ? ops[1] : NULL, &mo, &mm, &e);
		free(ops);
		if (rc != ERR_OK)
			return tool_fail(prog, &e);
		b = *mread_inst(mm);
		if (!human && mread_note(mm)[0] != '\0')
			fprintf(stderr, "%s: %s: %s\n", prog, mread_title(mm),
			    mread_note(mm));
	} else {
		free(ops);
		if ((rc = tool_material_make(&tm, &b, &e)) != ERR_OK)
			return tool_fail(prog, &e);
	}
	if (report_geom_any(&go) && ilist == NULL)
		ilist = "custom";
	if ((ilist != NULL && tool_instruments("-i", ilist, 1, mi,
	    REPORT_MAX_INSTR, &nmi, &e) != ERR_OK) ||
	    report_select(ilist != NULL ? mi : NULL, nmi, &go, &sel, &e) !=
	    ERR_OK) {
		mread_free(mm);
		return tool_fail(prog, &e);
	}
	if (afile_open(&af, out, &e) != ERR_OK) {
		mread_free(mm);
		return tool_fail(prog, &e);
	}
	rc = human ? report_material(af.fp, &b, mm ? mread_title(mm) : NULL,
	    mm ? mread_note(mm) : NULL, &o, &e) : ERR_OK;
	if (rc != ERR_OK)
		rc = tool_fail(prog, &e);
	else if (do_sweep)
		rc = print_sweep(af.fp, &sel, &b, &sw, &o, &unconverged);
	else
		rc = print_readings(af.fp, &sel, &b, mm, &o, human, &unconverged);
	mread_free(mm);
	if (rc == 0 && afile_commit(&af, &e) != ERR_OK)
		rc = tool_fail(prog, &e);
	if (rc != 0) {
		afile_abort(&af);
		fclose(stdout);
		return rc;
	}
	rc = tool_close_stdout(prog);
	return rc != 0 ? rc : unconverged ? 1 : 0;
}

int
main(int argc, char **argv)
{
	return tool_run_with_cal_stack(prog, glossmeter_main, argc, argv);
}
