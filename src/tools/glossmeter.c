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
#include "meter/meter.h"
#include "tool.h"

static const char *prog = "glossmeter";

#define MAX_INSTR 32

/* Geometry options: each one replaces one field of every instrument. */
typedef struct geom_override {
	double theta, src[2], rec[2], offset, std_ior, rotation, tilt;
	int have_theta, have_src, have_rec, have_offset, have_std, have_rot,
	    have_tilt;
} geom_override;

typedef struct selection {
	meter_instrument ins[MAX_INSTR];
	int n;
} selection;

static int
any_override(const geom_override *go)
{
	return go->have_theta || go->have_src || go->have_rec ||
	    go->have_offset || go->have_std || go->have_rot || go->have_tilt;
}

static void
apply_override(meter_instrument *ins, const geom_override *go)
{
	if (go->have_theta)
		ins->geom.theta = go->theta;
	if (go->have_src)
		memcpy(ins->geom.src, go->src, sizeof go->src);
	if (go->have_rec)
		memcpy(ins->geom.rec, go->rec, sizeof go->rec);
	if (go->have_offset)
		ins->offset = go->offset;
	if (go->have_std)
		ins->geom.std_ior = go->std_ior;
	if (go->have_rot)
		ins->geom.rotation = go->rotation;
	if (go->have_tilt)
		ins->geom.tilt = go->tilt;
}

static int
select_instruments(const char *list, const geom_override *go,
	selection *sel)
{
	const meter_instrument *mi[MAX_INSTR];
	err_rec e;
	int i;

	err_clear(&e);
	if (list == NULL) {
		for (sel->n = 0; sel->n < meter_instrument_count(); sel->n++)
			mi[sel->n] = meter_instrument_at(sel->n);
	} else if (tool_instruments("-i", list, 1, mi, MAX_INSTR, &sel->n, &e) !=
	    ERR_OK) {
		return tool_fail(prog, &e);
	}
	for (i = 0; i < sel->n; i++) {
		meter_instrument *m = &sel->ins[i];

		*m = mi[i] != NULL ? *mi[i] :
		    meter_instrument_custom(go->have_offset ? go->offset : 0.0);
		if (m->kind == METER_HAZE_INDEX) {
			/* defined on the D523 instruments: only the sample's
			 * turn and tilt and the standard apply */
			geom_override sample = *go;

			sample.have_theta = sample.have_src = sample.have_rec = 0;
			sample.have_offset = 0;
			apply_override(m, &sample);
		} else {
			apply_override(m, go);
		}
		if (m->kind == METER_GLOSS && m->offset != 0.0)
			m->kind = METER_HAZE;
		err_clear(&e);
		if (meter_geom_check(&m->geom, m->offset, &e) != ERR_OK) {
			fprintf(stderr, "%s: %s: %s\n", prog, m->id, e.msg);
			return 1;
		}
	}
	return 0;
}

static const char *
status_name(int status)
{
	return status == METER_CONVERGED ? "converged" :
	    status == METER_BUDGET ? "budget" : "undefined";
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

static int has_sides(const meter_instrument *m)
{
	return m->kind == METER_HAZE || m->kind == METER_DOI;
}

/* Whether the lobe is scaled by the standard's Fresnel factor. */
static int
fresnel_applied(const brdf_inst *b, const meter_opts *o)
{
	return o->fresnel_scale && b->model->has_lobe && !b->model->has_fresnel;
}

/* One reading per instrument; rows of text. */
static int
print_readings(FILE *fp, const selection *sel, const brdf_inst *b,
	mread_mat *mm, const meter_opts *o, int human, int *unconverged)
{
	meter_work w;
	err_rec e;
	int i, rc = 0;

	meter_work_init(&w);
	if (human)
		fprintf(fp, "%-9s %-32s %12s %10s %10s\n", "instrument", "reading",
		    "value", "error", "evals");
	else
		fprintf(fp, "instrument\treading\tvalue\terror\tevals\tstatus\t"
		    "fresnel%s\n", o->sides ? "\tplus\tminus" : "");
	for (i = 0; i < sel->n; i++) {
		const meter_instrument *m = &sel->ins[i];
		meter_reading r;

		err_clear(&e);
		if ((rc = meter_read(m, &m->geom, b, o, &w, &r, &e)) != ERR_OK ||
		    (mm != NULL && (rc = mread_check(mm, &e)) != ERR_OK))
			break;
		if (r.status != METER_CONVERGED) {
			fprintf(stderr, "%s: %s: %s\n", prog, m->id, r.note);
			*unconverged = 1;
		}
		if (human) {
			fprintf(fp, "%-10s %-32s ", m->id, m->title);
			print_num(fp, r.value, 12, 4, 1);
			fprintf(fp, " ");
			print_num(fp, r.err, 10, 2, 0);
			fprintf(fp, " %10ld%s\n", r.evals, r.status == METER_CONVERGED ?
			    "" : r.status == METER_BUDGET ? "  (budget spent)" :
			    "  (undefined)");
			if (o->sides && has_sides(m)) {
				fprintf(fp, "%-10s %-32s ", "", "  side toward the source");
				print_num(fp, r.side[0], 12, 4, 1);
				fprintf(fp, "\n%-10s %-32s ", "", "  side away from the source");
				print_num(fp, r.side[1], 12, 4, 1);
				fprintf(fp, "\n");
			}
		} else {
			fprintf(fp, "%s\t%s\t", m->id, m->column);
			print_num(fp, r.value, 0, 6, 1);
			fprintf(fp, "\t");
			print_num(fp, r.err, 0, 3, 0);
			fprintf(fp, "\t%ld\t%s\t", r.evals, status_name(r.status));
			if (m->kind == METER_HAZE_INDEX && fresnel_applied(b, o))
				fprintf(fp, "-");    /* two angles, two factors */
			else
				fprintf(fp, "%.6g", fresnel_applied(b, o) ?
				    num_fresnel_dielectric(m->geom.std_ior,
				    cos(m->geom.theta * NUM_DEGREE)) : 1.0);
			if (o->sides && has_sides(m)) {
				fprintf(fp, "\t");
				print_num(fp, r.side[0], 0, 6, 1);
				fprintf(fp, "\t");
				print_num(fp, r.side[1], 0, 6, 1);
			}
			else if (o->sides)
				fprintf(fp, "\t-\t-");
			fprintf(fp, "\n");
		}
	}
	meter_work_free(&w);
	if (rc != ERR_OK)
		return tool_fail(prog, &e);
	return 0;
}

typedef struct sweep {
	const char *param;
	double lo, hi;
	long n;
	int scale;              /* 0 model default, 1 linear, 2 log */
} sweep;

/* Whether the sweep of quantity which (as fit_quantity_find) is spaced
 * logarithmically. */
static int
sweep_is_log(const brdf_model *m, const sweep *sw, int which)
{
	if (sw->scale != 0)
		return sw->scale == 2;
	return which != FIT_SPEC && m->params[which].log_scale;
}

static int
print_sweep(FILE *fp, const selection *sel, const brdf_inst *base,
	const sweep *sw, const meter_opts *o, int *unconverged)
{
	meter_work w;
	err_rec e;
	long k;
	int rc = 0, which, log_scale, i;

	err_clear(&e);
	if (fit_quantity_find(base->model, sw->param, &which, &e) != ERR_OK)
		return tool_fail(prog, &e);
	log_scale = sweep_is_log(base->model, sw, which);
	if (log_scale && !(sw->lo > 0.0 && sw->hi > 0.0)) {
		fprintf(stderr, "%s: a log sweep needs positive bounds "
		    "(or -lin)\n", prog);
		return 1;
	}
	{       /* refuse a bad parameter before any output */
		brdf_inst probe = *base;

		err_clear(&e);
		if (fit_set(&probe, which, sw->lo, &e) != ERR_OK ||
		    fit_set(&probe, which, sw->hi, &e) != ERR_OK)
			return tool_fail(prog, &e);
	}
	fprintf(fp, "%s", sw->param);
	for (i = 0; i < sel->n; i++)
		fprintf(fp, "\t%s\t%s_err", sel->ins[i].column, sel->ins[i].column);
	fprintf(fp, "\n");
	meter_work_init(&w);
	for (k = 0; k < sw->n && rc == 0; k++) {
		double t = sw->n > 1 ? (double)k / (double)(sw->n - 1) : 0.0;
		double v = log_scale ? sw->lo * pow(sw->hi / sw->lo, t) :
		    sw->lo + (sw->hi - sw->lo) * t;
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
			fprintf(fp, "\t");
			print_num(fp, r.value, 0, 6, 1);
			fprintf(fp, "\t");
			print_num(fp, r.err, 0, 3, 0);
		}
		fprintf(fp, "\n");
	}
	meter_work_free(&w);
	if (rc != ERR_OK) {
		return tool_fail(prog, &e);
	}
	return 0;
}

static void
print_material(FILE *fp, const brdf_inst *b, const mread_mat *mm,
	const meter_opts *o)
{
	const brdf_model *m = b->model;
	int k;

	if (mm != NULL)
		fprintf(fp, "material %s\n", mread_title(mm));
	fprintf(fp, "model %s: %s\n", m->name, m->summary);
	if (mm == NULL || m->lobe_ctx == NULL) {
		fprintf(fp, "colour %g %g %g, specularity %g, %s", b->colour[0],
		    b->colour[1], b->colour[2], b->spec, b->metal ? "metal" :
		    "plastic");
		for (k = 0; k < m->nparams; k++)
			fprintf(fp, ", %s %g", m->params[k].name, b->p[k]);
		fprintf(fp, "\n");
	}
	if (mm != NULL && mread_note(mm)[0] != '\0')
		fprintf(fp, "note: %s\n", mread_note(mm));
	fprintf(fp, "Fresnel scaling: %s\n", !o->fresnel_scale ? "off" :
	    m->has_fresnel ? "off (the model has its own Fresnel term)" :
	    "specular part times F(standard, meter angle)");
	fprintf(fp, "luminance weights: %s\n\n", o->weighting == BRDF_WEIGHT_SRGB ?
	    "sRGB (0.2126, 0.7152, 0.0722)" :
	    "Radiance (0.265, 0.670, 0.065)");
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
	geom_override go;
	meter_opts o;
	selection sel;
	sweep sw;
	brdf_inst b;
	mread_mat *mm = NULL;
	const char *ilist = NULL, *out = "-";
	afile af;
	const char *const weights[] = { "srgb", "radiance", NULL };
	const int weight_values[] = { BRDF_WEIGHT_SRGB, BRDF_WEIGHT_RADIANCE };
	char **ops;
	int nops, human = 0, do_sweep = 0, list = 0, unconverged = 0, rc;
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
	if (any_override(&go) && ilist == NULL)
		ilist = "custom";
	if (select_instruments(ilist, &go, &sel) != 0) {
		mread_free(mm);
		return 1;
	}
	if (afile_open(&af, out, &e) != ERR_OK) {
		mread_free(mm);
		return tool_fail(prog, &e);
	}
	if (human)
		print_material(af.fp, &b, mm, &o);
	rc = do_sweep ? print_sweep(af.fp, &sel, &b, &sw, &o, &unconverged) :
	    print_readings(af.fp, &sel, &b, mm, &o, human, &unconverged);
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
