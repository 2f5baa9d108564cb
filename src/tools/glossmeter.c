/*
 * glossmeter -- standard gloss, haze and DOI readings of a reflection
 * model, integrated through the instruments' apertures.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/num.h"
#include "base/parse.h"
#include "meter/meter.h"
#include "tool.h"

static const char *prog = "glossmeter";

#define MAX_INSTR 32

static void
usage(FILE *fp)
{
	fprintf(fp,
	    "usage: glossmeter [-m model] [-d r g b] [-s spec] [-r rough] [-ry rough]\n"
	    "\t[-p name value] [-metal] [-i id[,id...]] [-F] [-t reltol] [-a abstol]\n"
	    "\t[-b budget] [-w srgb|radiance] [-sides] [-hsum] [-g angle] [-S par perp]\n"
	    "\t[-R par perp] [-o offset] [-std index] [-rot deg] [-tilt deg]\n"
	    "\t[-sweep param lo hi n [-lin | -log]] [-H] [-list] [-h]\n");
}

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
	char buf[512], *tok, *save = NULL;
	int i;

	sel->n = 0;
	if (list == NULL) {
		for (i = 0; i < meter_instrument_count(); i++)
			sel->ins[sel->n++] = *meter_instrument_at(i);
	} else {
		if (strlen(list) >= sizeof buf) {
			fprintf(stderr, "%s: -i list too long\n", prog);
			return 1;
		}
		strcpy(buf, list);
		for (tok = strtok_r(buf, ",", &save); tok != NULL;
		    tok = strtok_r(NULL, ",", &save)) {
			const meter_instrument *m = meter_instrument_find(tok);

			if (sel->n == MAX_INSTR) {
				fprintf(stderr, "%s: too many instruments\n", prog);
				return 1;
			}
			if (strcmp(tok, "custom") == 0) {
				sel->ins[sel->n++] = meter_instrument_custom(
				    go->have_offset ? go->offset : 0.0);
				continue;
			}
			if (m == NULL) {
				fprintf(stderr, "%s: unknown instrument '%s' "
				    "(try -list)\n", prog, tok);
				return 1;
			}
			sel->ins[sel->n++] = *m;
		}
		if (sel->n == 0) {
			fprintf(stderr, "%s: -i names no instrument\n", prog);
			return 1;
		}
	}
	for (i = 0; i < sel->n; i++) {
		meter_instrument *m = &sel->ins[i];
		err_rec e;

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

static void
list_instruments(void)
{
	int i;

	for (i = 0; i < meter_instrument_count(); i++) {
		const meter_instrument *m = meter_instrument_at(i);

		printf("%s\t%s\t%s\ttheta %g\tsource %g x %g\treceptor %g x %g"
		    "\toffset %g\n", m->id, m->column, m->title, m->geom.theta,
		    m->geom.src[0], m->geom.src[1], m->geom.rec[0],
		    m->geom.rec[1], m->offset);
	}
}

static const char *
status_name(int status)
{
	return status == CUB_CONVERGED ? "converged" : "budget";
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
print_readings(const selection *sel, const brdf_inst *b, const meter_opts *o,
	int human, int *unconverged)
{
	meter_work w;
	err_rec e;
	int i, rc = 0;

	meter_work_init(&w);
	if (human)
		printf("%-9s %-32s %12s %10s %10s\n", "instrument", "reading",
		    "value", "error", "evals");
	else
		printf("instrument\treading\tvalue\terror\tevals\tstatus\t"
		    "fresnel%s\n", o->sides ? "\tplus\tminus" : "");
	for (i = 0; i < sel->n; i++) {
		const meter_instrument *m = &sel->ins[i];
		meter_reading r;

		err_clear(&e);
		if ((rc = meter_read(m, &m->geom, b, o, &w, &r, &e)) != ERR_OK)
			break;
		if (r.status != CUB_CONVERGED) {
			fprintf(stderr, "%s: %s: evaluation budget spent; the "
			    "reading has not converged\n", prog, m->id);
			*unconverged = 1;
		}
		if (human) {
			printf("%-10s %-32s %12.4f %10.2g %10ld%s\n", m->id,
			    m->title, r.value, r.err, r.evals,
			    r.status == CUB_CONVERGED ? "" : "  (budget spent)");
			if (o->sides && has_sides(m))
				printf("%-10s %-32s %12.4f\n%-10s %-32s %12.4f\n",
				    "", "  side toward the source", r.side[0],
				    "", "  side away from the source", r.side[1]);
		} else {
			printf("%s\t%s\t%.6f\t%.3g\t%ld\t%s\t", m->id,
			    m->column, r.value, r.err, r.evals,
			    status_name(r.status));
			if (m->kind == METER_HAZE_INDEX && fresnel_applied(b, o))
				printf("-");    /* two angles, two factors */
			else
				printf("%.6g", fresnel_applied(b, o) ?
				    num_fresnel_dielectric(m->geom.std_ior,
				    cos(m->geom.theta * NUM_DEGREE)) : 1.0);
			if (o->sides && has_sides(m))
				printf("\t%.6f\t%.6f", r.side[0], r.side[1]);
			else if (o->sides)
				printf("\t-\t-");
			printf("\n");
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

/* Set the swept quantity on b; "spec" or a model parameter ("rough" is
 * the model's roughness parameter). */
static int
sweep_set(brdf_inst *b, const char *param, double v, err_rec *e)
{
	const brdf_model *m = b->model;
	int k;

	if (strcmp(param, "spec") == 0) {
		b->spec = v;
	} else {
		k = strcmp(param, "rough") == 0 ? m->roughness :
		    brdf_param_index(m, param);
		if (k < 0)
			return err_set(e, ERR_INPUT, "model '%s' has no "
			    "parameter '%s' to sweep", m->name, param);
		brdf_inst_set(b, k, v);
		/* an isotropic sweep of alpha_x takes alpha_y along */
		if (m->params[k].same_as < 0) {
			int j;

			for (j = 0; j < m->nparams; j++)
				if (m->params[j].same_as == k &&
				    !(b->set & (1u << j)))
					b->p[j] = v;
		}
	}
	return brdf_inst_finish(b, e);
}

static int
sweep_is_log(const brdf_model *m, const sweep *sw)
{
	int k;

	if (sw->scale != 0)
		return sw->scale == 2;
	if (strcmp(sw->param, "spec") == 0)
		return 0;
	k = strcmp(sw->param, "rough") == 0 ? m->roughness :
	    brdf_param_index(m, sw->param);
	return k >= 0 && m->params[k].log_scale;
}

static int
print_sweep(const selection *sel, const brdf_inst *base, const sweep *sw,
	const meter_opts *o, int *unconverged)
{
	int log_scale = sweep_is_log(base->model, sw), i;
	meter_work w;
	err_rec e;
	long k;
	int rc = 0;

	if (log_scale && !(sw->lo > 0.0 && sw->hi > 0.0)) {
		fprintf(stderr, "%s: a log sweep needs positive bounds "
		    "(or -lin)\n", prog);
		return 1;
	}
	{       /* refuse a bad parameter before any output */
		brdf_inst probe = *base;

		err_clear(&e);
		if (sweep_set(&probe, sw->param, sw->lo, &e) != ERR_OK ||
		    sweep_set(&probe, sw->param, sw->hi, &e) != ERR_OK)
			return tool_fail(prog, &e);
	}
	printf("%s", sw->param);
	for (i = 0; i < sel->n; i++)
		printf("\t%s\t%s_err", sel->ins[i].column, sel->ins[i].column);
	printf("\n");
	meter_work_init(&w);
	for (k = 0; k < sw->n && rc == 0; k++) {
		double t = sw->n > 1 ? (double)k / (double)(sw->n - 1) : 0.0;
		double v = log_scale ? sw->lo * pow(sw->hi / sw->lo, t) :
		    sw->lo + (sw->hi - sw->lo) * t;
		brdf_inst b = *base;

		err_clear(&e);
		if ((rc = sweep_set(&b, sw->param, v, &e)) != ERR_OK)
			break;
		printf("%.9g", v);
		for (i = 0; i < sel->n; i++) {
			meter_reading r;

			rc = meter_read(&sel->ins[i], &sel->ins[i].geom, &b, o,
			    &w, &r, &e);
			if (rc != ERR_OK)
				break;
			if (r.status != CUB_CONVERGED) {
				fprintf(stderr, "%s: %s at %s = %g: evaluation "
				    "budget spent\n", prog, sel->ins[i].id,
				    sw->param, v);
				*unconverged = 1;
			}
			printf("\t%.6f\t%.3g", r.value, r.err);
		}
		printf("\n");
	}
	meter_work_free(&w);
	if (rc != ERR_OK) {
		fflush(stdout);
		return tool_fail(prog, &e);
	}
	return 0;
}

static void
print_material(const brdf_inst *b, const meter_opts *o)
{
	const brdf_model *m = b->model;
	int k;

	printf("model %s: %s\n", m->name, m->summary);
	printf("colour %g %g %g, specularity %g, %s", b->colour[0],
	    b->colour[1], b->colour[2], b->spec, b->metal ? "metal" : "plastic");
	for (k = 0; k < m->nparams; k++)
		printf(", %s %g", m->params[k].name, b->p[k]);
	printf("\nFresnel scaling: %s\n", !o->fresnel_scale ? "off" :
	    m->has_fresnel ? "off (the model has its own Fresnel term)" :
	    "specular part times F(standard, meter angle)");
	printf("luminance weights: %s\n\n", o->weighting == BRDF_WEIGHT_SRGB ?
	    "sRGB (0.2126, 0.7152, 0.0722)" :
	    "Radiance (0.265, 0.670, 0.065)");
}

static int
pair(int argc, char **argv, int *i, double lo, double hi, double v[2])
{
	return tool_real(prog, argc, argv, i, lo, hi, &v[0]) ||
	    tool_real(prog, argc, argv, i, lo, hi, &v[1]);
}

int
main(int argc, char **argv)
{
	tool_material tm;
	geom_override go;
	meter_opts o;
	selection sel;
	sweep sw;
	brdf_inst b;
	const char *ilist = NULL;
	int i, human = 0, do_sweep = 0, unconverged = 0, rc;
	err_rec e;

	tool_material_init(&tm, "ward-gmd");
	memset(&go, 0, sizeof go);
	memset(&sw, 0, sizeof sw);
	meter_opts_init(&o);
	for (i = 1; i < argc; i++) {
		const char *a = argv[i];
		double v;

		rc = tool_material_option(prog, argc, argv, &i, &tm);
		if (rc < 0)
			return 1;
		if (rc > 0)
			continue;
		if (strcmp(a, "-h") == 0) {
			usage(stdout);
			return tool_close_stdout(prog);
		} else if (strcmp(a, "-list") == 0) {
			list_instruments();
			printf("\n");
			tool_list_models();
			return tool_close_stdout(prog);
		} else if (strcmp(a, "-i") == 0) {
			if ((ilist = tool_next(prog, argc, argv, &i)) == NULL)
				return 1;
		} else if (strcmp(a, "-F") == 0) {
			o.fresnel_scale = 1;
		} else if (strcmp(a, "-t") == 0) {
			if (tool_real(prog, argc, argv, &i, 1e-13, 0.1, &o.rel_tol))
				return 1;
		} else if (strcmp(a, "-a") == 0) {
			if (tool_real(prog, argc, argv, &i, 0.0, 100.0, &o.abs_tol))
				return 1;
		} else if (strcmp(a, "-b") == 0) {
			if (tool_real(prog, argc, argv, &i, 1000.0, 1e12, &v))
				return 1;
			o.max_evals = (long)v;
		} else if (strcmp(a, "-w") == 0) {
			const char *t = tool_next(prog, argc, argv, &i);

			if (t == NULL)
				return 1;
			if (strcmp(t, "srgb") == 0)
				o.weighting = BRDF_WEIGHT_SRGB;
			else if (strcmp(t, "radiance") == 0)
				o.weighting = BRDF_WEIGHT_RADIANCE;
			else {
				fprintf(stderr, "%s: -w: unknown weighting '%s' "
				    "(srgb or radiance)\n", prog, t);
				return 1;
			}
		} else if (strcmp(a, "-sides") == 0) {
			o.sides = 1;
		} else if (strcmp(a, "-hsum") == 0) {
			o.haze_sum = 1;
		} else if (strcmp(a, "-g") == 0) {
			if (tool_real(prog, argc, argv, &i, -1e9, 1e9, &go.theta))
				return 1;
			go.have_theta = 1;
		} else if (strcmp(a, "-S") == 0) {
			if (pair(argc, argv, &i, -1e9, 1e9, go.src))
				return 1;
			go.have_src = 1;
		} else if (strcmp(a, "-R") == 0) {
			if (pair(argc, argv, &i, -1e9, 1e9, go.rec))
				return 1;
			go.have_rec = 1;
		} else if (strcmp(a, "-o") == 0) {
			if (tool_real(prog, argc, argv, &i, -1e9, 1e9, &go.offset))
				return 1;
			go.offset = fabs(go.offset);
			go.have_offset = 1;
		} else if (strcmp(a, "-std") == 0) {
			if (tool_real(prog, argc, argv, &i, -1e9, 1e9, &go.std_ior))
				return 1;
			go.have_std = 1;
		} else if (strcmp(a, "-rot") == 0) {
			if (tool_real(prog, argc, argv, &i, -360.0, 360.0,
			    &go.rotation))
				return 1;
			go.have_rot = 1;
		} else if (strcmp(a, "-tilt") == 0) {
			if (tool_real(prog, argc, argv, &i, -1e9, 1e9, &go.tilt))
				return 1;
			go.have_tilt = 1;
		} else if (strcmp(a, "-sweep") == 0) {
			if ((sw.param = tool_next(prog, argc, argv, &i)) == NULL ||
			    tool_real(prog, argc, argv, &i, -1e300, 1e300, &sw.lo) ||
			    tool_real(prog, argc, argv, &i, -1e300, 1e300, &sw.hi) ||
			    tool_real(prog, argc, argv, &i, 1.0, 100000.0, &v))
				return 1;
			if (v != floor(v)) {
				fprintf(stderr, "%s: -sweep: the step count %g is "
				    "not a whole number\n", prog, v);
				return 1;
			}
			sw.n = (long)v;
			do_sweep = 1;
		} else if (strcmp(a, "-lin") == 0) {
			sw.scale = 1;
		} else if (strcmp(a, "-log") == 0) {
			sw.scale = 2;
		} else if (strcmp(a, "-H") == 0) {
			human = 1;
		} else {
			fprintf(stderr, "%s: unknown option '%s'\n", prog, a);
			usage(stderr);
			return 1;
		}
	}
	err_clear(&e);
	if ((rc = tool_material_make(&tm, &b, &e)) != ERR_OK)
		return tool_fail(prog, &e);
	if (any_override(&go) && ilist == NULL)
		ilist = "custom";
	if (select_instruments(ilist, &go, &sel) != 0)
		return 1;
	if (human)
		print_material(&b, &o);
	rc = do_sweep ? print_sweep(&sel, &b, &sw, &o, &unconverged) :
	    print_readings(&sel, &b, &o, human, &unconverged);
	if (rc != 0) {
		fclose(stdout);
		return rc;
	}
	rc = tool_close_stdout(prog);
	return rc != 0 ? rc : unconverged ? 1 : 0;
}
