/*
 * flopfit -- fit multi-angle CIELAB readings of effect paint: the command
 * line as a fit plan (src/colour/flop_plan.h), the inputs and their notes,
 * the plan's report on standard output or its materials in a file.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/afile.h"
#include "base/err.h"
#include "base/parse.h"
#include "colour/flop_plan.h"
#include "tool.h"

static const char *const prog = "flopfit";

struct options {
	flop_plan plan;
	const char *columns;    /* -columns: names of a headerless table */
	int skip_out_of_plane;  /* -z */
	int human, summary, polar, defaults;
	const char *output;     /* -o */
};

/* The plan's own setters, whose messages name the option */
#define PLAN_SETTER(fn) static int \
	opt_##fn(const tool_opt *t, char **arg, err_rec *e) \
	{ return flop_plan_##fn(t->dest, t->name, arg[1], e); }
PLAN_SETTER(interp) PLAN_SETTER(angles) PLAN_SETTER(white)
PLAN_SETTER(primaries) PLAN_SETTER(illums) PLAN_SETTER(base)
PLAN_SETTER(mirror) PLAN_SETTER(alpha) PLAN_SETTER(name)

/* -g20, -g60, -g85: a glossy coat given by its D523 reading */
static int
opt_gloss(const tool_opt *t, char **arg, err_rec *e)
{
	char id[16];

	snprintf(id, sizeof id, "d523-%s", t->name + 2);
	return flop_plan_gloss(t->dest, t->name, meter_instrument_find(id),
		arg[1], e);
}

static void
print_defaults(const flop_plan *p)
{
	int k;

	printf("-interp");
	for (k = 0; k < p->nkinds; k++)
		printf("%c%s", k ? ',' : ' ', flop_kind_name(p->kinds[k]));
	printf(" -angles %s", p->nangles == 0 ? "all" : "");
	for (k = 0; k < p->nangles; k++)
		printf("%s%g", k ? "," : "", p->angles[k]);
	printf(" -white %s -primaries %s -norm %s -c %s -ior %g -base %s\n",
		p->white, p->primaries, p->norm == FLOP_NORM_PEAK ? "peak" : "white",
		p->clamp == FLOP_CLAMP_HOLD ? "hold" : "none", p->ior,
		coat_ss_name(p->ss));
}

#define PLAN(nm, f, mv, text) { .name = nm, .kind = TOOL_CALL, .nval = 1, \
	.fn = f, .dest = p, .metavar = mv, .help = text }
#define GLOSS(nm, text) { .name = nm, .kind = TOOL_CALL, .nval = 1, \
	.numbers = 1, .fn = opt_gloss, .dest = p, .metavar = "gloss", \
	.help = text }
#define OLD(old, new) { .name = old, .kind = TOOL_OLD, .new_name = new }

/* 0 to go on with the operands in *files, TOOL_DONE after -h or
 * -defaults, or an exit status after a message. */
static int
parse_options(int argc, char **argv, struct options *o, char ***files,
	int *nfiles)
{
	static const char *const norms[] = { "white", "peak", NULL };
	static const int norm_values[] = { FLOP_NORM_WHITE, FLOP_NORM_PEAK };
	static const char *const clamps[] = { "hold", "none", NULL };
	static const int clamp_values[] = { FLOP_CLAMP_HOLD, FLOP_CLAMP_NONE };
	flop_plan *p = &o->plan;
	int rc, nout;
	tool_opt opts[] = {
		PLAN("-interp", opt_interp, "pchip,quad,lngamma|all", "A monotone "
		  "cubic in ln g, the paper's quadratic in g, a quadratic in ln g; "
		  "default pchip,quad, or pchip (-curve, -polar; -o the first)."),
		PLAN("-angles", opt_angles, "g,...|all", "The fit angles; default "
		  "all: every positive angle, scored by leaving one out."),
		{ .name = "-c", .kind = TOOL_CHOICE, .dest = &p->clamp,
		  .choices = clamps, .values = clamp_values, .metavar = "hold|none",
		  .help = "A quadratic beyond a stationary point in the fitted "
		  "range: held (the paper's clamp, default) or not." },
		PLAN("-white", opt_white, "white", "The CIELAB white (d65/2, "
		  "d65/10, d50/2, d50/10; default: the white the column headers "
		  "name, else d65/2)."),
		PLAN("-primaries", opt_primaries, "srgb|radiance", "The RGB "
		  "primaries of the base coat (default srgb)."),
		{ .name = "-norm", .kind = TOOL_CHOICE, .dest = &p->norm,
		  .choices = norms, .values = norm_values, .metavar = "white|peak",
		  .help = "The base coat's C_max: a perfect diffuser's (the "
		  "paper's, default) or the brightest channel (gonio's)." },
		{ .name = "-select", .kind = TOOL_STRINGS, .dest = p->include,
		  .seen = &p->ninclude, .max = FLOP_PLAN_PATTERNS,
		  .metavar = "pattern", .help = "Only the samples whose name "
		  "matches the shell pattern (repeatable)." },
		{ .name = "-exclude", .kind = TOOL_STRINGS, .dest = p->exclude,
		  .seen = &p->nexclude, .max = FLOP_PLAN_PATTERNS,
		  .metavar = "pattern", .help = "Leave out the samples whose name "
		  "matches (repeatable)." },
		PLAN("-illum", opt_illums, "angles", "Only the samples at these "
		  "illumination angles, comma-separated (repeatable)."),
		{ .name = "-z", .kind = TOOL_FLAG, .dest = &o->skip_out_of_plane,
		  .help = "Skip out-of-plane geometries (45as25az90), warned." },
		{ .name = "-columns", .kind = TOOL_STRING, .dest = &o->columns,
		  .metavar = "names", .help = "The columns of a table without a "
		  "header, comma-separated (sample,geometry,L,a,b or "
		  "name,illum,aspec,L,C,h)." },
		PLAN("-C", opt_mirror, "mirror", "A clear coat with a smooth first "
		  "surface (a Fresnel mirror)."),
		PLAN("-r", opt_alpha, "alpha", "A clear coat with a glossy first "
		  "surface of RMS slope alpha."),
		GLOSS("-g20", "A glossy clear coat whose first surface reads this "
		  "20 degree gloss."),
		GLOSS("-g60", "The same by its 60 degree gloss."),
		GLOSS("-g85", "The same by its 85 degree gloss."),
		{ .name = "-ior", .kind = TOOL_REAL, .nval = 1, .lo = COAT_IOR_MIN,
		  .hi = COAT_IOR_MAX, .dest = &p->ior, .metavar = "ior",
		  .help = "The clear coat's index (default 1.5)." },
		PLAN("-base", opt_base, "sum|through|bare", "How the readings' base "
		  "coat lies under the clear coat (default through: the readings "
		  "are of the coated panel)."),
		{ .name = "-H", .kind = TOOL_FLAG, .dest = &o->human,
		  .help = "The fit table, human-readable." },
		{ .name = "-summary", .kind = TOOL_FLAG, .dest = &o->summary,
		  .help = "Hold-out errors pooled per interpolant and angle." },
		{ .name = "-curve", .kind = TOOL_REAL, .nval = 1, .lo = 1e-3,
		  .hi = 90, .dest = &p->curve_step, .metavar = "step",
		  .help = "A table of the readings and the fitted curves every step "
		  "degrees." },
		{ .name = "-polar", .kind = TOOL_REAL, .nval = 1, .lo = 0, .hi = 89,
		  .dest = &p->polar_theta, .seen = &o->polar, .metavar = "theta",
		  .help = "A table of the BRDF in the plane of incidence for light "
		  "at theta degrees." },
		{ .name = "-o", .kind = TOOL_STRING, .dest = &o->output,
		  .metavar = "file.rad", .help = "Write Radiance BRTDfunc materials "
		  "to the file (- for standard output) instead of the table." },
		PLAN("-M", opt_name, "name", "The material's name (one sample; "
		  "default the sample's)."),
		{ .name = "-defaults", .kind = TOOL_FLAG, .dest = &o->defaults,
		  .help = "Print the settings, as options, and exit." },
		OLD("-f", "-interp"), OLD("-a", "-angles"), OLD("-w", "-white"),
		OLD("-p", "-primaries"), OLD("-n", "-norm"), OLD("-s", "-select"),
		OLD("-x", "-exclude"), OLD("-i", "-ior"), OLD("-t", "-base"),
		OLD("-m", "-summary"),
		{ .name = NULL }
	};
	const tool_cmd cmd = { .prog = "flopfit", .operands = "[file ...]",
		.about = "Fit multi-angle CIELAB readings of effect paint: "
		"interpolants, flop index, hold-out errors, tables for plotting "
		"and Radiance materials.", .opts = opts, .max_ops = -1,
		.more = "Input comes from the files, or from standard input when "
		"there are none or a file is -." };

	memset(o, 0, sizeof *o);
	flop_plan_init(p);
	if ((rc = tool_parse(&cmd, argc, argv, files, nfiles)) != 0)
		return rc;
	nout = o->human + o->summary + (p->curve_step > 0) + o->polar +
		(o->output != NULL);
	if (o->defaults) {
		print_defaults(p);
		rc = TOOL_DONE;
	} else if (nout > 1)
		rc = tool_usage_error(&cmd, "-H, -summary, -curve, -polar and -o "
			"exclude each other");
	else if (p->name != NULL && o->output == NULL)
		rc = tool_usage_error(&cmd, "-M names the material of -o");
	if (rc != 0) {
		free(*files);
		return rc;
	}
	flop_plan_output(p, o->output != NULL ? FLOP_OUT_RAD : o->summary ?
		FLOP_OUT_SUMMARY : p->curve_step > 0 ? FLOP_OUT_CURVES : o->polar ?
		FLOP_OUT_POLAR : o->human ? FLOP_OUT_HUMAN : FLOP_OUT_TABLE);
	return 0;
}

/* Read one input into set and say what the reader skipped or assumed. */
static int
read_input(const char *path, const struct options *o, flop_set *set)
{
	int flags = o->skip_out_of_plane ? FLOP_READ_SKIP_OUT_OF_PLANE : 0;
	int notes = set->nnotes;
	err_rec e;

	err_clear(&e);
	if (flop_read_path(path, flags, o->columns, set, &e) != ERR_OK) {
		if (o->columns == NULL && strstr(e.msg, "without a header") != NULL)
			snprintf(e.msg + strlen(e.msg), sizeof e.msg - strlen(e.msg),
				" (-columns names them)");
		return tool_fail(prog, &e);
	}
	for (; notes < set->nnotes; notes++)
		fprintf(stderr, "%s: %s\n", prog, set->notes[notes]);
	return 0;
}

/* The CIELAB white, and what the column headers said of it. */
static int
choose_white(flop_plan *p, const flop_set *set)
{
	enum flop_white_from how;
	err_rec e;

	err_clear(&e);
	if (flop_plan_resolve_white(p, set, &how, &e) != ERR_OK) {
		snprintf(e.msg + strlen(e.msg), sizeof e.msg - strlen(e.msg),
			": give -white");
		return tool_fail(prog, &e);
	}
	if (how == FLOP_WHITE_CONTRADICTED)
		fprintf(stderr, "%s: %s:%ld: warning: the column headers are for "
			"white %s, -white says %s\n", prog, set->white_file,
			set->white_line, set->white, p->white);
	else if (how == FLOP_WHITE_HEADERS)
		fprintf(stderr, "%s: %s:%ld: CIELAB white %s, from the column "
			"headers (-white overrides)\n", prog, set->white_file,
			set->white_line, p->white);
	else if (how == FLOP_WHITE_HEADERS_NO_OBSERVER)
		fprintf(stderr, "%s: %s:%ld: CIELAB white %s: the column headers "
			"name %s and no observer, taken as 2 degrees (-white "
			"overrides)\n", prog, set->white_file, set->white_line,
			p->white, set->white);
	return 0;
}

/* The chosen samples, fitted; 0 or the exit status after a message. */
static int
fit(struct options *o, flop_set *set, flop_result **res, int *nr)
{
	flop_plan *p = &o->plan;
	err_rec e;

	err_clear(&e);
	if (flop_plan_select(p, set) == 0) {
		fprintf(stderr, "%s: no sample matches the -select/-exclude patterns "
			"and -illum angles\n", prog);
		return 1;
	}
	if (p->name != NULL && set->n > 1) {
		fprintf(stderr, "%s: -M: %d samples, one material name (choose one "
			"with -select or -illum)\n", prog, set->n);
		return 1;
	}
	if (flop_plan_resolve_coat(p, &e) != ERR_OK) {
		if (p->gloss_ins != NULL)
			err_prefix(&e, "-g%.0f", p->gloss_ins->geom.theta);
		return tool_fail(prog, &e);
	}
	if (flop_plan_run(p, set, res, nr, &e) != ERR_OK) {
		if (e.code == ERR_INPUT && e.file[0] == '\0')
			err_prefix(&e, "-angles");
		return tool_fail(prog, &e);
	}
	return 0;
}

int
main(int argc, char **argv)
{
	/* static: the signal handler reads it until exit */
	static afile_batch outs;
	struct options o;
	flop_result *res = NULL;
	flop_set set;
	afile *af = NULL;
	err_rec e;
	char **files;
	int nfiles, rc, i, nr = 0;

	if ((rc = parse_options(argc, argv, &o, &files, &nfiles)) != 0)
		return rc == TOOL_DONE ? tool_close_stdout(prog) : rc;
	err_clear(&e);
	flop_set_init(&set);
	rc = nfiles == 0 ? read_input("-", &o, &set) : 0;
	for (i = 0; i < nfiles && rc == 0; i++)
		rc = read_input(files[i], &o, &set);
	free(files);
	if (rc == 0 && (rc = choose_white(&o.plan, &set)) == 0)
		rc = fit(&o, &set, &res, &nr);
	/* -o: the materials land whole or not at all */
	if (rc == 0 && o.output != NULL) {
		afile_batch_init(&outs);
		tool_guard_outputs(&outs);
		if ((af = afile_batch_open(&outs, o.output, &e)) == NULL)
			rc = tool_fail(prog, &e);
		for (i = 0; i < nr && rc == 0; i++)
			if (res[i].energy.scale < 1) {
				fprintf(stderr, "%s: note: sample '%s' (%s:%ld): ", prog,
					res[i].s->name, res[i].s->file, res[i].s->line);
				flop_report_energy(stderr, "", &res[i]);
			}
	}
	if (rc == 0 && (flop_report_write(af != NULL ? af->fp : stdout, &o.plan,
	    res, nr, prog, &e) != ERR_OK || (af != NULL &&
	    afile_batch_commit(&outs, &e) != ERR_OK)))
		rc = tool_fail(prog, &e);
	if (af != NULL)
		afile_batch_abort(&outs);
	if (rc == 0)
		rc = tool_close_stdout(prog);
	free(res);
	flop_set_free(&set);
	return rc;
}
