#include "tool.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"
#include "meter/meter.h"

int
tool_fail(const char *prog, const err_rec *e)
{
	err_print(stderr, prog, e);
	return err_exit_status(e->code);
}

int
tool_close_stdout(const char *prog)
{
	if (fflush(stdout) != 0 || ferror(stdout) || fclose(stdout) != 0) {
		fprintf(stderr, "%s: cannot write standard output: %s\n", prog,
			strerror(errno));
		return 2;
	}
	return 0;
}

const char *
tool_next(const char *prog, int argc, char **argv, int *i)
{
	if (*i + 1 >= argc) {
		fprintf(stderr, "%s: option %s needs a value\n", prog, argv[*i]);
		return NULL;
	}
	return argv[++*i];
}

void
tool_material_init(tool_material *tm, const char *default_model)
{
	memset(tm, 0, sizeof *tm);
	tm->model = default_model;
}

static tool_material *
cur_material(const tool_opt *o)
{
	return *(tool_material **)o->dest;
}

static int
mat_model(const tool_opt *o, char **arg, err_rec *e)
{
	(void)e;
	cur_material(o)->model = arg[1];
	return ERR_OK;
}

static int
mat_colour(const tool_opt *o, char **arg, err_rec *e)
{
	tool_material *tm = cur_material(o);
	int k, rc;

	for (k = 0; k < 3; k++)
		if ((rc = parse_real(arg[1 + k], arg[0], 0.0, 1.0, &tm->colour[k],
		    e)) != ERR_OK)
			return rc;
	tm->have_colour = 1;
	return ERR_OK;
}

static int
mat_spec(const tool_opt *o, char **arg, err_rec *e)
{
	tool_material *tm = cur_material(o);

	tm->have_spec = 1;
	return parse_real(arg[1], arg[0], 0.0, 1.0, &tm->spec, e);
}

static int
mat_rough(const tool_opt *o, char **arg, err_rec *e)
{
	tool_material *tm = cur_material(o);
	int y = arg[0][2] == 'y';

	*(y ? &tm->have_rough_y : &tm->have_rough) = 1;
	return parse_real(arg[1], arg[0], 0.0, 1e12,
		y ? &tm->rough_y : &tm->rough, e);
}

static int
mat_param(const tool_opt *o, char **arg, err_rec *e)
{
	tool_material *tm = cur_material(o);

	if (tm->npset == TOOL_MAX_PSET)
		return err_set(e, ERR_INPUT, "more than %d -p options",
			TOOL_MAX_PSET);
	tm->pname[tm->npset] = arg[1];
	return parse_real(arg[2], arg[0], -1e300, 1e300,
		&tm->pvalue[tm->npset++], e);
}

static int
mat_metal(const tool_opt *o, char **arg, err_rec *e)
{
	(void)arg;
	(void)e;
	cur_material(o)->metal = 1;
	return ERR_OK;
}

int
tool_opt_budget(const tool_opt *o, char **arg, err_rec *e)
{
	double v;
	int rc = parse_real(arg[1], arg[0], 1000.0, 1e12, &v, e);

	if (rc == ERR_OK)
		*(long *)o->dest = (long)v;
	return rc;
}

void
tool_material_opts(tool_material **cur, tool_opt *out)
{
	const tool_opt t[TOOL_MATERIAL_OPTS] = {
		{ .name = "-m", .kind = TOOL_CALL, .nval = 1, .fn = mat_model,
		  .metavar = "model", .help = "The reflection model (default "
		  "ward-gmd; -list names them with their parameters)." },
		{ .name = "-d", .kind = TOOL_CALL, .nval = 3, .numbers = 1,
		  .fn = mat_colour, .metavar = "r g b", .help = "The colour C, "
		  "each channel in [0, 1] (default 0.5 0.5 0.5)." },
		{ .name = "-s", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = mat_spec, .metavar = "spec", .help = "The specularity in "
		  "[0, 1] (default 0.05; 1 for the models with Fresnel)." },
		{ .name = "-r", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = mat_rough, .metavar = "rough", .help = "The model's "
		  "roughness parameter (alpha_x, exponent, m or alpha)." },
		{ .name = "-ry", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = mat_rough, .metavar = "rough", .help = "alpha_y of an "
		  "anisotropic Ward form (default: alpha_x)." },
		{ .name = "-p", .kind = TOOL_CALL, .nval = 2, .fn = mat_param,
		  .metavar = "name value", .help = "Any model parameter by name "
		  "(repeatable)." },
		{ .name = "-metal", .kind = TOOL_CALL, .fn = mat_metal,
		  .help = "Colour the highlight with C, as Radiance's metal." },
	};
	int k;

	for (k = 0; k < TOOL_MATERIAL_OPTS; k++) {
		out[k] = t[k];
		out[k].dest = cur;
	}
	memset(&out[k], 0, sizeof out[k]);
}

int
tool_material_make(const tool_material *tm, brdf_inst *b, err_rec *e)
{
	const brdf_model *m = brdf_find(tm->model);
	int k;

	if (m == NULL)
		return err_set(e, ERR_INPUT, "unknown model '%s' (try -list)",
			tm->model);
	brdf_inst_init(b, m);
	if (tm->have_colour)
		memcpy(b->colour, tm->colour, sizeof b->colour);
	if (tm->have_spec)
		b->spec = tm->spec;
	b->metal = tm->metal;
	if (tm->have_rough) {
		if (m->roughness < 0)
			return err_set(e, ERR_INPUT, "model '%s' has no roughness "
				"parameter for -r", m->name);
		brdf_inst_set(b, m->roughness, tm->rough);
	}
	if (tm->have_rough_y) {
		int iy = brdf_param_index(m, "alpha_y");

		if (iy < 0)
			return err_set(e, ERR_INPUT, "model '%s' is not anisotropic: "
				"no -ry", m->name);
		brdf_inst_set(b, iy, tm->rough_y);
	}
	for (k = 0; k < tm->npset; k++) {
		int ip = brdf_param_index(m, tm->pname[k]);

		if (ip < 0)
			return err_set(e, ERR_INPUT, "model '%s' has no parameter "
				"'%s'", m->name, tm->pname[k]);
		brdf_inst_set(b, ip, tm->pvalue[k]);
	}
	return brdf_inst_finish(b, e);
}

int
tool_instruments(const char *what, const char *list, int custom,
	const meter_instrument **out, int max, int *n, err_rec *e)
{
	const char *s = list;

	*n = 0;
	while (*s != '\0') {
		size_t len = strcspn(s, ",");
		char id[64];

		if (len == 0)
			return err_set(e, ERR_INPUT, "%s: an empty item in '%s'",
				what, list);
		if (*n == max)
			return err_set(e, ERR_INPUT, "%s: at most %d instruments",
				what, max);
		snprintf(id, sizeof id, "%.*s", (int)len, s);
		if (custom && strcmp(id, "custom") == 0)
			out[*n] = NULL;
		else if ((out[*n] = meter_instrument_find(id)) == NULL)
			return err_set(e, ERR_INPUT, "%s: unknown instrument "
				"'%.*s' (try -list)", what, (int)len, s);
		++*n;
		s += len + (s[len] == ',');
		if (*s == '\0' && s[-1] == ',')
			return err_set(e, ERR_INPUT, "%s: an empty item in '%s'",
				what, list);
	}
	if (*n == 0)
		return err_set(e, ERR_INPUT, "%s names no instrument", what);
	return ERR_OK;
}

char *
tool_command_line(const char *name, int argc, char **argv)
{
	size_t len = strlen(name) + 1;
	char *buf, *p;
	int i;

	for (i = 1; i < argc; i++)
		len += strlen(argv[i]) + 3;
	if ((buf = malloc(len)) == NULL)
		return NULL;
	p = buf + sprintf(buf, "%s", name);
	for (i = 1; i < argc; i++) {
		const char *a = argv[i], *c;
		int quote = a[0] == '\0' || strpbrk(a, " \t'\"()*$;|&<>?[]") != NULL;

		*p++ = ' ';
		if (quote)
			*p++ = '\'';
		for (c = a; *c; c++)
			*p++ = *c == '\n' || *c == '\r' || *c == '\'' ? '?' : *c;
		if (quote)
			*p++ = '\'';
	}
	*p = '\0';
	return buf;
}

void
tool_list(FILE *fp)
{
	int i, k;

	for (i = 0; i < meter_instrument_count(); i++) {
		const meter_instrument *m = meter_instrument_at(i);

		fprintf(fp, "%s\t%s\t%s\ttheta %g\tsource %g x %g\treceptor %g x "
			"%g\toffset %g\n", m->id, m->column, m->title, m->geom.theta,
			m->geom.src[0], m->geom.src[1], m->geom.rec[0], m->geom.rec[1],
			m->offset);
	}
	fprintf(fp, "\n");

	for (i = 0; i < brdf_count(); i++) {
		const brdf_model *m = brdf_at(i);

		fprintf(fp, "%s\t%s\n", m->name, m->summary);
		for (k = 0; k < m->nparams; k++) {
			const brdf_param *p = &m->params[k];

			fprintf(fp, "\t-p %s\t[%g, %g] default %g%s: %s\n", p->name,
				p->lo, p->hi, p->def,
				k == m->roughness ? " (-r)" : "", p->meaning);
		}
	}
}
