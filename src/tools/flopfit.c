/*
 * flopfit -- fit multi-angle CIELAB readings of effect paint: interpolant
 * coefficients, flop index, hold-out errors and base-coat gamut notes;
 * tables of the curves and of the BRDF for plotting; Radiance BRTDfunc
 * materials of the paint, bare or under a clear coat.
 */
#include <fnmatch.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/afile.h"
#include "base/err.h"
#include "base/parse.h"
#include "colour/coat.h"
#include "colour/flop.h"
#include "colour/lab.h"
#include "tool.h"

static const char *const prog = "flopfit";

#define MAX_PATTERNS 64

struct options {
	enum flop_kind kinds[FLOP_NKINDS];  /* which interpolants, in order */
	int nkinds;
	int kinds_given;        /* -f */
	double angles[FLOP_MAX_ANGLES];
	int nangles;            /* 0: every positive angle */
	const char *white, *primaries;
	int white_given;        /* -w */
	const char *columns;    /* -columns: names of a headerless table */
	double illums[FLOP_MAX_ANGLES];     /* -illum: only these */
	int nillums;
	enum flop_norm norm;
	enum flop_clamp clamp;
	const char *include[MAX_PATTERNS], *exclude[MAX_PATTERNS];
	int ninclude, nexclude;
	int skip_out_of_plane;
	int human;
	int summary;
	int energy;             /* the albedo is needed: fit table, -H, -polar, -o */
	/* tables and materials */
	double curve_step;      /* -curve: > 0 */
	double polar_theta;     /* -polar: illumination, degrees */
	int polar;
	const char *output;     /* -o */
	const char *mat_name;   /* -M */
	/* clear coat */
	int coat;               /* 0 none, 1 mirror, 2 glossy */
	double alpha;           /* -r */
	const meter_instrument *gloss_ins;  /* -g20 .. */
	double gloss;
	double ior;
	enum coat_ss ss;
};

/* Everything printed for one sample and one interpolant. */
struct result {
	const flop_sample *s;
	flop_curve curve;
	flop_holdout hold;
	flop_base base;
	double fi;
	int fi_measured;
	coat co;                /* when o->coat */
	double coat_gloss;      /* the first surface's reading at 20° */
	int loo;                /* hold-out by leaving one out */
	coat_energy energy;     /* albedo of the material, and the base's scale */
};

/* -C mirror, -r alpha, -g20/-g60/-g85 gloss: one clear coat. */
static int
set_coat(struct options *o, const char *opt, int form, err_rec *e)
{
	if (o->coat != 0 && !(form == 1 && o->coat == 1))
		return err_set(e, ERR_INPUT, "%s: one clear coat only (-C, -r, -g20, "
			"-g60, -g85)", opt);
	o->coat = form;
	return ERR_OK;
}

static int
opt_mirror(const tool_opt *t, char **arg, err_rec *e)
{
	if (strcmp(arg[1], "mirror") != 0)
		return err_set(e, ERR_INPUT, "-C: unknown coat '%s' (known: mirror; "
			"-r or -g20 for a glossy one)", arg[1]);
	return set_coat(t->dest, t->name, 1, e);
}

static int
opt_alpha(const tool_opt *t, char **arg, err_rec *e)
{
	struct options *o = t->dest;
	int rc = parse_real(arg[1], t->name, COAT_ALPHA_MIN, COAT_ALPHA_MAX,
		&o->alpha, e);

	return rc != ERR_OK ? rc : set_coat(o, t->name, 2, e);
}

/* -g20, -g60, -g85: a glossy coat given by its D523 reading */
static int
opt_gloss(const tool_opt *t, char **arg, err_rec *e)
{
	struct options *o = t->dest;
	char id[16];
	int rc = parse_real(arg[1], t->name, 0.01, 2000, &o->gloss, e);

	if (rc != ERR_OK || (rc = set_coat(o, t->name, 2, e)) != ERR_OK)
		return rc;
	snprintf(id, sizeof id, "d523-%s", t->name + 2);
	o->gloss_ins = meter_instrument_find(id);
	return ERR_OK;
}

static int
opt_kinds(const tool_opt *t, char **arg, err_rec *e)
{
	struct options *o = t->dest;
	int rc = flop_kind_list(arg[1], o->kinds, &o->nkinds, e);

	if (rc != ERR_OK)
		err_prefix(e, "%s", t->name);
	o->kinds_given = 1;
	return rc;
}

static int
opt_angles(const tool_opt *t, char **arg, err_rec *e)
{
	struct options *o = t->dest;
	int rc;

	if (strcmp(arg[1], "all") == 0) {
		o->nangles = 0;
		return ERR_OK;
	}
	if ((rc = parse_real_list(arg[1], t->name, -90, 180, o->angles,
	    FLOP_MAX_ANGLES, &o->nangles, e)) != ERR_OK)
		return rc;
	if (o->nangles < 2)
		return err_set(e, ERR_INPUT, "%s: at least 2 angles are needed",
			t->name);
	return ERR_OK;
}

static int
opt_illum(const tool_opt *t, char **arg, err_rec *e)
{
	struct options *o = t->dest;
	int n, rc = parse_real_list(arg[1], t->name, 0, 90, o->illums + o->nillums,
		FLOP_MAX_ANGLES - o->nillums, &n, e);

	if (rc == ERR_OK)
		o->nillums += n;
	return rc;
}

static int
opt_white(const tool_opt *t, char **arg, err_rec *e)
{
	struct options *o = t->dest;
	double xyz[3];

	if (lab_white_lookup(arg[1], xyz, e) != ERR_OK) {
		err_prefix(e, "%s", t->name);
		return ERR_INPUT;
	}
	o->white = arg[1];
	o->white_given = 1;
	return ERR_OK;
}

static int
opt_primaries(const tool_opt *t, char **arg, err_rec *e)
{
	const lab_primaries *p;

	if (lab_primaries_lookup(arg[1], &p, e) != ERR_OK) {
		err_prefix(e, "%s", t->name);
		return ERR_INPUT;
	}
	*(const char **)t->dest = arg[1];
	return ERR_OK;
}

static int
opt_base(const tool_opt *t, char **arg, err_rec *e)
{
	if (coat_ss_lookup(arg[1], t->dest, e) != ERR_OK) {
		err_prefix(e, "%s", t->name);
		return ERR_INPUT;
	}
	return ERR_OK;
}

static int
opt_name(const tool_opt *t, char **arg, err_rec *e)
{
	if (arg[1][0] == '\0' || strpbrk(arg[1], " \t\n\r") != NULL)
		return err_set(e, ERR_INPUT, "%s: material name '%s' must be one "
			"word", t->name, arg[1]);
	*(const char **)t->dest = arg[1];
	return ERR_OK;
}

static void
print_defaults(const struct options *o)
{
	int k;

	printf("-interp ");
	for (k = 0; k < o->nkinds; k++)
		printf("%s%s", k ? "," : "", flop_kind_name(o->kinds[k]));
	printf(" -angles ");
	if (o->nangles == 0)
		printf("all");
	for (k = 0; k < o->nangles; k++)
		printf("%s%g", k ? "," : "", o->angles[k]);
	printf(" -white %s -primaries %s -norm %s -c %s -ior %g -base %s\n",
		o->white, o->primaries, o->norm == FLOP_NORM_PEAK ? "peak" : "white",
		o->clamp == FLOP_CLAMP_HOLD ? "hold" : "none", o->ior,
		coat_ss_name(o->ss));
}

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
	int defaults = 0, rc;
	tool_opt opts[] = {
		{ .name = "-interp", .kind = TOOL_CALL, .nval = 1, .fn = opt_kinds,
		  .dest = o, .metavar = "pchip,quad,lngamma|all", .help = "The "
		  "interpolants: a monotone cubic in ln g (pchip), the paper's "
		  "quadratic in g (quad), a quadratic in ln g (lngamma); default "
		  "pchip,quad for the fit tables, pchip for -curve, -polar and -o "
		  "(which take the first one named)." },
		{ .name = "-angles", .kind = TOOL_CALL, .nval = 1, .fn = opt_angles,
		  .dest = o, .metavar = "g,...|all", .help = "The fit angles; "
		  "default all: every positive angle, scored by leaving one out." },
		{ .name = "-c", .kind = TOOL_CHOICE, .dest = &o->clamp,
		  .choices = clamps, .values = clamp_values, .metavar = "hold|none", .help = "What a "
		  "quadratic does beyond a stationary point inside the fitted "
		  "range: hold its value (the paper's clamp, default) or not." },
		{ .name = "-white", .kind = TOOL_CALL, .nval = 1, .fn = opt_white,
		  .dest = o, .metavar = "white", .help = "The CIELAB white (d65/2, "
		  "d65/10, d50/2, d50/10; default: the white the column headers "
		  "name, else d65/2)." },
		{ .name = "-primaries", .kind = TOOL_CALL, .nval = 1,
		  .fn = opt_primaries, .dest = &o->primaries,
		  .metavar = "srgb|radiance", .help = "The RGB primaries of the "
		  "base coat (default srgb)." },
		{ .name = "-norm", .kind = TOOL_CHOICE, .dest = &o->norm,
		  .choices = norms, .values = norm_values, .metavar = "white|peak", .help = "The base coat's "
		  "normalisation: a perfect diffuser's reflection of the source "
		  "(the paper's, default) or the brightest channel (gonio's)." },
		{ .name = "-select", .kind = TOOL_STRINGS, .dest = o->include,
		  .seen = &o->ninclude, .max = MAX_PATTERNS, .metavar = "pattern",
		  .help = "Only the samples whose name matches the shell pattern "
		  "(repeatable)." },
		{ .name = "-exclude", .kind = TOOL_STRINGS, .dest = o->exclude,
		  .seen = &o->nexclude, .max = MAX_PATTERNS, .metavar = "pattern",
		  .help = "Leave out the samples whose name matches (repeatable)." },
		{ .name = "-illum", .kind = TOOL_CALL, .nval = 1, .fn = opt_illum,
		  .dest = o, .metavar = "angles", .help = "Only the samples at these "
		  "illumination angles, comma-separated (repeatable)." },
		{ .name = "-z", .kind = TOOL_FLAG, .dest = &o->skip_out_of_plane,
		  .help = "Skip out-of-plane geometries (45as25az90) with a warning "
		  "instead of refusing them." },
		{ .name = "-columns", .kind = TOOL_STRING, .dest = &o->columns,
		  .metavar = "names", .help = "The columns of a table without a "
		  "header, comma-separated (sample,geometry,L,a,b or "
		  "name,illum,aspec,L,C,h)." },
		{ .name = "-C", .kind = TOOL_CALL, .nval = 1, .fn = opt_mirror,
		  .dest = o, .metavar = "mirror", .help = "A clear coat with a "
		  "smooth first surface (a Fresnel mirror)." },
		{ .name = "-r", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = opt_alpha, .dest = o, .metavar = "alpha", .help = "A clear "
		  "coat with a glossy first surface of RMS slope alpha." },
		{ .name = "-g20", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = opt_gloss, .dest = o, .metavar = "gloss", .help = "A glossy "
		  "clear coat whose first surface reads this 20 degree gloss." },
		{ .name = "-g60", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = opt_gloss, .dest = o, .metavar = "gloss", .help = "The same "
		  "by its 60 degree gloss." },
		{ .name = "-g85", .kind = TOOL_CALL, .nval = 1, .numbers = 1,
		  .fn = opt_gloss, .dest = o, .metavar = "gloss", .help = "The same "
		  "by its 85 degree gloss." },
		{ .name = "-ior", .kind = TOOL_REAL, .nval = 1, .lo = COAT_IOR_MIN,
		  .hi = COAT_IOR_MAX, .dest = &o->ior, .metavar = "ior",
		  .help = "The clear coat's index (default 1.5)." },
		{ .name = "-base", .kind = TOOL_CALL, .nval = 1, .fn = opt_base,
		  .dest = &o->ss, .metavar = "sum|through|bare", .help = "How the "
		  "readings' base coat lies under the clear coat (default "
		  "through: the readings are of the coated panel)." },
		{ .name = "-H", .kind = TOOL_FLAG, .dest = &o->human,
		  .help = "Human-readable output instead of the tab-separated "
		  "table." },
		{ .name = "-summary", .kind = TOOL_FLAG, .dest = &o->summary,
		  .help = "Only the hold-out errors pooled per interpolant and "
		  "angle." },
		{ .name = "-curve", .kind = TOOL_REAL, .nval = 1, .lo = 1e-3,
		  .hi = 90, .dest = &o->curve_step, .metavar = "step",
		  .help = "A table of the readings and the fitted curves every step "
		  "degrees." },
		{ .name = "-polar", .kind = TOOL_REAL, .nval = 1, .lo = 0, .hi = 89,
		  .dest = &o->polar_theta, .seen = &o->polar, .metavar = "theta",
		  .help = "A table of the BRDF in the plane of incidence for light "
		  "at theta degrees." },
		{ .name = "-o", .kind = TOOL_STRING, .dest = &o->output,
		  .metavar = "file.rad", .help = "Write Radiance BRTDfunc materials "
		  "to the file (- for standard output) instead of the table." },
		{ .name = "-M", .kind = TOOL_CALL, .nval = 1, .fn = opt_name,
		  .dest = &o->mat_name, .metavar = "name", .help = "The material's "
		  "name (one sample; default the sample's)." },
		{ .name = "-defaults", .kind = TOOL_FLAG, .dest = &defaults,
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
	/* reports compare the default with the paper's interpolant */
	o->kinds[0] = FLOP_PCHIP;
	o->kinds[1] = FLOP_QUAD;
	o->nkinds = 2;
	o->white = "d65/2";
	o->primaries = "srgb";
	o->norm = FLOP_NORM_WHITE;     /* the paper's */
	o->clamp = FLOP_CLAMP_HOLD;
	o->ior = 1.5;
	o->ss = COAT_SS_THROUGH;
	if ((rc = tool_parse(&cmd, argc, argv, files, nfiles)) != 0)
		return rc;
	if (defaults) {
		print_defaults(o);
		free(*files);
		return TOOL_DONE;
	}
	if (o->human + o->summary + (o->curve_step > 0) + o->polar +
	    (o->output != NULL) > 1)
		rc = tool_usage_error(&cmd, "-H, -summary, -curve, -polar and -o "
			"exclude each other");
	else if (o->mat_name != NULL && o->output == NULL)
		rc = tool_usage_error(&cmd, "-M names the material of -o");
	if (rc != 0) {
		free(*files);
		return rc;
	}
	o->energy = !o->summary && o->curve_step <= 0;
	/* a table or a material shows one interpolant: the default, or the
	 * first one named */
	if ((!o->kinds_given || o->output != NULL) &&
	    (o->curve_step > 0 || o->polar || o->output != NULL))
		o->nkinds = 1;
	return 0;
}

static int
read_input(const char *path, const struct options *o, flop_set *set)
{
	int flags = o->skip_out_of_plane ? FLOP_READ_SKIP_OUT_OF_PLANE : 0;
	int skipped = set->skipped, notes = set->nnotes, rc;
	err_rec e;
	FILE *fp;

	err_clear(&e);
	if (strcmp(path, "-") == 0) {
		rc = flop_read_columns(stdin, "<stdin>", flags, o->columns, set, &e);
	} else {
		if ((fp = fopen(path, "r")) == NULL) {
			err_set_errno(&e, "cannot open", path);
			return tool_fail(prog, &e);
		}
		rc = flop_read_columns(fp, path, flags, o->columns, set, &e);
		fclose(fp);
	}
	if (rc != ERR_OK) {
		if (o->columns == NULL && strstr(e.msg, "without a header") != NULL)
			snprintf(e.msg + strlen(e.msg), sizeof e.msg - strlen(e.msg),
				" (-columns names them)");
		return tool_fail(prog, &e);
	}
	for (; notes < set->nnotes; notes++)
		fprintf(stderr, "%s: %s\n", prog, set->notes[notes]);
	if (set->skipped > skipped)
		fprintf(stderr, "%s: %s:%ld: warning: skipped %d out-of-plane "
			"geometr%s ('%s' first)\n", prog, set->skipped_file,
			set->skipped_line, set->skipped - skipped,
			set->skipped - skipped == 1 ? "y" : "ies", set->skipped_label);
	set->skipped = 0;       /* count per input */
	return 0;
}

/* -s, -x match the sample name ("Panel @15") or the panel's; -illum its
 * illumination */
static int
selected(const struct options *o, const flop_sample *s)
{
	int i, in = o->ninclude == 0;

	for (i = 0; i < o->ninclude && !in; i++)
		in = fnmatch(o->include[i], s->name, 0) == 0 ||
			fnmatch(o->include[i], s->panel, 0) == 0;
	for (i = 0; i < o->nexclude && in; i++)
		in = fnmatch(o->exclude[i], s->name, 0) != 0 &&
			fnmatch(o->exclude[i], s->panel, 0) != 0;
	if (in && o->nillums > 0) {
		for (i = 0; i < o->nillums &&
		    fabs(o->illums[i] - s->illumination) > 1e-9; i++)
			;
		in = i < o->nillums;
	}
	return in;
}

/*
 * The CIELAB white: -w, else the one the column headers name, said on
 * stderr; a -w that contradicts them is warned about.
 */
static int
choose_white(struct options *o, const flop_set *set)
{
	double a[3], b[3];
	err_rec e;

	err_clear(&e);
	if (set->white[0] == '\0')
		return 0;
	if (o->white_given) {
		if (lab_white_lookup(set->white, a, &e) != ERR_OK ||
		    lab_white_lookup(o->white, b, &e) != ERR_OK ||
		    a[0] != b[0] || a[2] != b[2])
			fprintf(stderr, "%s: %s:%ld: warning: the column headers are "
				"for white %s, -white says %s\n", prog, set->white_file,
				set->white_line, set->white, o->white);
		return 0;
	}
	if (lab_white_lookup(set->white, a, &e) != ERR_OK) {
		fprintf(stderr, "%s: %s:%ld: the column headers' white %s is not "
			"known (known: %s): give -white\n", prog, set->white_file,
			set->white_line, set->white, lab_white_names());
		return 1;
	}
	o->white = set->white;
	fprintf(stderr, "%s: %s:%ld: CIELAB white %s, from the column headers "
		"(-white overrides)\n", prog, set->white_file, set->white_line,
		set->white);
	return 0;
}

static int
fit_one(const struct options *o, const lab_space *sp, const flop_sample *s,
	enum flop_kind kind, struct result *r)
{
	err_rec e;

	err_clear(&e);
	r->s = s;
	if (flop_fit(s, kind, o->clamp, o->nangles ? o->angles : NULL, o->nangles,
	    &r->curve, &e) != ERR_OK) {
		if (e.file[0] == '\0')
			err_prefix(&e, "-angles");
		return tool_fail(prog, &e);
	}
	/* every positive angle fitted: leave one out; else the others */
	r->loo = o->nangles == 0;
	if (r->loo)
		flop_holdout_loo(s, kind, o->clamp, &r->hold);
	else
		flop_holdout_eval(s, &r->curve, &r->hold);
	if (flop_sample_index(s, &r->curve, &r->fi, &r->fi_measured, &e) != ERR_OK
	    || flop_base_init(&r->base, &r->curve, sp, o->norm, &e) != ERR_OK ||
	    (o->coat && coat_init(&r->co, &r->base, o->coat == 1 ? COAT_MIRROR
	    : COAT_GLOSSY, o->ior, o->alpha, o->ss, s->illumination, &e)
	    != ERR_OK) || (o->energy && coat_conserve(&r->base, o->coat ?
	    &r->co : NULL, &r->energy, &e) != ERR_OK) ||
	    (!o->coat && flop_base_split(&r->base) != ERR_OK)) {
		if (e.file[0] == '\0')
			snprintf(e.file, sizeof e.file, "%s", s->file), e.line = s->line;
		return tool_fail(prog, &e);
	}
	return 0;
}

/* ---- tables for plotting ------------------------------------------------------ */

static void
print_curves(const struct options *o, const struct result *r, int nr)
{
	int i, j;

	printf("sample\tfit\tgamma\tL\ta\tb\n");
	for (i = 0; i < nr; i++) {
		const flop_curve *c = &r[i].curve;
		double g, lab[3];
		long k, n = (long)ceil((c->hi - c->lo) / o->curve_step - 1e-9);

		if (i == 0 || r[i - 1].s != r[i].s)
			for (j = 0; j < r[i].s->n; j++) {
				const flop_reading *x = &r[i].s->r[j];

				printf("%s\treading\t%g\t%.4f\t%.4f\t%.4f\n", r[i].s->name,
					x->aspecular, x->lab[0], x->lab[1], x->lab[2]);
			}
		for (k = 0; k <= n; k++) {
			g = k == n ? c->hi : c->lo + k * o->curve_step;
			flop_eval(c, g, lab);
			printf("%s\t%s\t%.6g\t%.6f\t%.6f\t%.6f\n", r[i].s->name,
				flop_kind_name(c->kind), g, lab[0], lab[1], lab[2]);
		}
	}
}

/* The BRDF in the plane of incidence: light at -theta, view at every
 * degree from -89 (source side) to 89 (specular side). */
static void
print_polar(const struct options *o, const struct result *r, int nr)
{
	double t = o->polar_theta * NUM_DEGREE;
	vec3 l = v3(-sin(t), 0, cos(t));
	int i, d;

	printf("sample\tfit\tview\tr\tg\tb\tfirst_surface\tmirror\n");
	for (i = 0; i < nr; i++)
		for (d = -89; d <= 89; d++) {
			double p = d * NUM_DEGREE, rho[3], fs = 0, m = 0;
			vec3 v = v3(sin(p), 0, cos(p));

			if (o->coat) {
				coat_eval(&r[i].co, l, v, rho);
				fs = coat_fs_eval(&r[i].co, l, v);
				m = coat_mirror(&r[i].co, v.z);
			} else
				flop_base_eval(&r[i].base, l, v, rho);
			printf("%s\t%s\t%d\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\n",
				r[i].s->name, flop_kind_name(r[i].curve.kind), d, rho[0],
				rho[1], rho[2], fs, d == (int)lround(o->polar_theta) ? m : 0.0);
		}
}

/* The material's albedo, and the scaling that kept it at most 1. */
static void
print_energy(FILE *fp, const char *lead, const struct result *x)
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

/* A sample name as one Radiance word. */
static void
material_name(const struct options *o, const flop_sample *s, char *out,
	size_t size)
{
	size_t i;

	snprintf(out, size, "%s", o->mat_name != NULL ? o->mat_name : s->name);
	for (i = 0; out[i] != '\0'; i++)
		if (out[i] == ' ' || out[i] == '\t' || out[i] == '"' ||
		    out[i] == '#' || out[i] == '!')
			out[i] = '_';
}

/* The materials of -o, in the run's batch of outputs, which lands whole
 * or not at all. */
static int
write_materials(const struct options *o, const struct result *r, int nr)
{
	/* static: the signal handler reads it until exit */
	static afile_batch outs;
	afile *af;
	err_rec e;
	int i, rc = ERR_OK;

	err_clear(&e);
	afile_batch_init(&outs);
	tool_guard_outputs(&outs);
	if ((af = afile_batch_open(&outs, o->output, &e)) == NULL)
		return tool_fail(prog, &e);
	for (i = 0; i < nr && rc == ERR_OK; i++) {
		const struct result *x = &r[i];
		char name[FLOP_NAME_MAX];

		material_name(o, x->s, name, sizeof name);
		if (x->energy.scale < 1) {
			fprintf(stderr, "%s: note: sample '%s' (%s:%ld): ", prog,
				x->s->name, x->s->file, x->s->line);
			print_energy(stderr, "", x);
		}
		fprintf(af->fp, "%s# %s: sample '%s' (%s:%ld), %s through ",
			i ? "\n" : "", prog, x->s->name, x->s->file, x->s->line,
			x->curve.kind == FLOP_PCHIP ? "monotone cubic in ln g" :
			x->curve.kind == FLOP_LNGAMMA ? "quadratic in ln g" :
			"quadratic in g");
		for (int j = 0; j < x->curve.nfit; j++)
			fprintf(af->fp, "%s%g", j ? "," : "", x->curve.fit[j]);
		fprintf(af->fp, "\n# base coat: %s primaries, %s white, %s "
			"normalisation (C_max %.6g)\n", o->primaries, o->white,
			o->norm == FLOP_NORM_PEAK ? "peak" : "white", x->base.cmax);
		if (o->coat == 1)
			fprintf(af->fp, "# clear coat: index %g, smooth (Fresnel mirror), "
				"20 deg gloss %.2f; base %s\n", o->ior, x->coat_gloss,
				o->ss == COAT_SS_SUM ? "added as read (sum)" :
				o->ss == COAT_SS_BARE ? "bare, put under the coat" :
				"seen through the coat");
		else if (o->coat == 2)
			fprintf(af->fp, "# clear coat: index %g, ward-gmd first surface, "
				"alpha %.6g, 20 deg gloss %.2f; base %s\n", o->ior, o->alpha,
				x->coat_gloss, o->ss == COAT_SS_SUM ? "added as read (sum)" :
				o->ss == COAT_SS_BARE ? "bare, put under the coat" :
				"seen through the coat");
		fprintf(af->fp, "# albedo at most %.4f (at %g deg incidence)",
			x->energy.max, x->energy.theta);
		if (x->energy.scale < 1)
			fprintf(af->fp, "; base scaled by %.4f: %.4f at %g deg before",
				x->energy.scale, x->energy.max_before, x->energy.theta_before);
		fprintf(af->fp, "\n# diffuse part (front diffuse reals) %.6g %.6g %.6g\n",
			x->base.diffuse[0], x->base.diffuse[1], x->base.diffuse[2]);
		fprintf(af->fp, "# needs %s on RAYPATH\n", COAT_CAL_FILE);
		rc = coat_write_rad(af->fp, name, &x->base, o->coat ? &x->co : NULL,
			&e);
	}
	if (rc == ERR_OK)
		rc = afile_batch_commit(&outs, &e);
	if (rc != ERR_OK) {
		afile_batch_abort(&outs);
		return tool_fail(prog, &e);
	}
	return 0;
}

/* Every hold-out angle that occurs, ascending. */
static int
holdout_angles(const struct result *r, int nr, double *out)
{
	int i, j, k, n = 0;

	for (i = 0; i < nr; i++)
		for (j = 0; j < r[i].hold.n; j++) {
			double a = r[i].hold.angle[j];

			for (k = 0; k < n && out[k] != a; k++)
				;
			if (k == n && n < FLOP_MAX_ANGLES)
				out[n++] = a;
		}
	for (i = 1; i < n; i++)
		for (j = i; j > 0 && out[j - 1] > out[j]; j--) {
			double t = out[j];

			out[j] = out[j - 1];
			out[j - 1] = t;
		}
	return n;
}

static void
print_angles(const flop_curve *c)
{
	int i;

	for (i = 0; i < c->nfit; i++)
		printf("%s%g", i ? "," : "", c->fit[i]);
}

static void
print_tsv(const struct result *r, int nr)
{
	static const char ch[3] = { 'L', 'a', 'b' };
	double ang[FLOP_MAX_ANGLES];
	int na = holdout_angles(r, nr, ang), i, j, k;

	printf("sample\tfile\tillum\tfit\tangles");
	for (k = 0; k < 3; k++)
		printf("\t%c_c0\t%c_c1\t%c_c2", ch[k], ch[k], ch[k]);
	for (k = 0; k < 3; k++)
		printf("\t%c_hold", ch[k]);
	printf("\tflop_index\tfi_from\tholdout_by\tholdouts\tdE00_mean\tdE76_mean"
		"\tdE00_max");
	for (j = 0; j < na; j++)
		printf("\tdE00@%g\tdE76@%g", ang[j], ang[j]);
	printf("\tcmax\tclamped\trgb_min\talbedo_max\talbedo_at\tbase_scale\n");
	for (i = 0; i < nr; i++) {
		const struct result *x = &r[i];

		printf("%s\t%s\t%g\t%s\t", x->s->name, x->s->file,
			x->s->illumination, flop_kind_name(x->curve.kind));
		print_angles(&x->curve);
		for (k = 0; k < 3; k++)
			if (x->curve.kind == FLOP_PCHIP)    /* no coefficients */
				printf("\t-\t-\t-");
			else
				printf("\t%.12g\t%.12g\t%.12g", x->curve.coef[k][0],
					x->curve.coef[k][1], x->curve.coef[k][2]);
		for (k = 0; k < 3; k++)
			if (x->curve.held[k])
				printf("\t%.4f", x->curve.hold[k]);
			else
				printf("\t-");
		printf("\t%.4f\t%s\t%s\t%d", x->fi, x->fi_measured ? "measured"
			: "fit", x->loo ? "loo" : "rest", x->hold.n);
		if (x->hold.n > 0)
			printf("\t%.4f\t%.4f\t%.4f", x->hold.mean00, x->hold.mean76,
				x->hold.max00);
		else
			printf("\t-\t-\t-");
		for (j = 0; j < na; j++) {
			for (k = 0; k < x->hold.n && x->hold.angle[k] != ang[j]; k++)
				;
			if (k < x->hold.n)
				printf("\t%.4f\t%.4f", x->hold.de00[k], x->hold.de76[k]);
			else
				printf("\t-\t-");
		}
		printf("\t%.6g\t%.4f\t%.6g\t%.4f\t%g\t%.4f\n", x->base.cmax,
			x->base.clamped, x->base.rgb_min, x->energy.max, x->energy.theta,
			x->energy.scale);
	}
}

/* Pooled hold-out errors of one interpolant at one angle (every angle
 * when all is set): mean, p95 and maximum of both differences. */
static int
summary_row(const struct result *r, int nr, enum flop_kind kind, double angle,
	int all)
{
	double *d00, *d76, st[6];
	int i, k, n = 0, rc;

	d00 = calloc((size_t)(nr + 1) * FLOP_MAX_ANGLES, sizeof *d00);
	d76 = calloc((size_t)(nr + 1) * FLOP_MAX_ANGLES, sizeof *d76);
	if (d00 == NULL || d76 == NULL) {
		free(d00);
		free(d76);
		fprintf(stderr, "%s: out of memory\n", prog);
		return 2;
	}
	for (i = 0; i < nr; i++)
		for (k = 0; k < r[i].hold.n; k++)
			if (r[i].curve.kind == kind &&
			    (all || r[i].hold.angle[k] == angle)) {
				d00[n] = r[i].hold.de00[k];
				d76[n++] = r[i].hold.de76[k];
			}
	rc = flop_stats(d00, n, &st[0], &st[1], &st[2]) == ERR_OK &&
		flop_stats(d76, n, &st[3], &st[4], &st[5]) == ERR_OK ? 0 : 2;
	if (rc == 0 && n > 0) {
		printf("%s\t", flop_kind_name(kind));
		if (all)
			printf("all");
		else
			printf("%g", angle);
		printf("\t%d", n);
		for (k = 0; k < 6; k++)
			printf("\t%.4f", st[k]);
		printf("\n");
	} else if (rc != 0)
		fprintf(stderr, "%s: out of memory\n", prog);
	free(d00);
	free(d76);
	return rc;
}

static int
print_summary(const struct options *o, const struct result *r, int nr)
{
	double ang[FLOP_MAX_ANGLES];
	int na = holdout_angles(r, nr, ang), kind, j, rc = 0;

	printf("fit\tangle\tn\tdE00_mean\tdE00_p95\tdE00_max\tdE76_mean"
		"\tdE76_p95\tdE76_max\n");
	for (kind = 0; kind < o->nkinds && rc == 0; kind++) {
		for (j = 0; j < na && rc == 0; j++)
			rc = summary_row(r, nr, o->kinds[kind], ang[j], 0);
		if (rc == 0)
			rc = summary_row(r, nr, o->kinds[kind], 0, 1);
	}
	return rc;
}

static void
print_human(const struct options *o, const struct result *r, int nr)
{
	static const char *const ch[3] = { "L*", "a*", "b*" };
	int i, j, k;

	for (i = 0; i < nr; i++) {
		const struct result *x = &r[i];
		const flop_curve *c = &x->curve;
		const char *u = c->kind == FLOP_LNGAMMA ? "u" : "g";

		if (i == 0 || r[i - 1].s != x->s) {
			if (i > 0)
				printf("\n");
			printf("%s (%s:%ld), %g degree illumination, angles",
				x->s->name, x->s->file, x->s->line, x->s->illumination);
			for (j = 0; j < x->s->n; j++)
				printf(" %g", x->s->r[j].aspecular);
			printf("\n  flop index %.2f (%s)\n", x->fi, x->fi_measured ?
				"measured at 15/45/110" : "from the fit: a reading at "
				"15, 45 or 110 is missing");
		}
		printf("  %s, fitted at ", c->kind == FLOP_PCHIP ? "monotone cubic "
			"in u = ln g (pchip)" : c->kind == FLOP_LNGAMMA ?
			"quadratic in u = ln g" : "quadratic in g (the paper's)");
		print_angles(c);
		printf(" (g in degrees)\n");
		for (k = 0; k < 3 && c->kind == FLOP_PCHIP; k++) {
			printf("    %s through the readings, slopes d%s/du", ch[k], ch[k]);
			for (j = 0; j < c->nfit; j++)
				printf(" %.4g", c->knot_d[k][j]);
			printf("\n");
		}
		for (k = 0; k < 3 && c->kind != FLOP_PCHIP; k++) {
			printf("    %s = %.6g %+.6g %s %+.6g %s^2", ch[k], c->coef[k][0],
				c->coef[k][1], u, c->coef[k][2], u);
			if (c->held[k])
				printf(", held beyond g = %.1f", c->hold[k]);
			if (c->nfit > 3)    /* three angles are fitted exactly */
				printf(", rms %.3g", c->rms[k]);
			printf("\n");
		}
		if (x->hold.n > 0) {
			printf("    hold-out dE00%s:", x->loo ? " (leave one out)" : "");
			for (j = 0; j < x->hold.n; j++)
				printf(" %g: %.2f", x->hold.angle[j], x->hold.de00[j]);
			printf("; mean %.2f (dE*ab mean %.2f)\n", x->hold.mean00,
				x->hold.mean76);
		} else
			printf("    no hold-out angle: every positive angle was fitted\n");
		printf("    base coat (%s, %s, %s): C_max %.4g", o->primaries, o->white,
			o->norm == FLOP_NORM_PEAK ? "peak" : "white", x->base.cmax);
		if (o->norm == FLOP_NORM_PEAK)
			printf(" at g = %.1f", x->base.cmax_gamma);
		if (x->base.clamped > 0 || x->base.rgb_min < 0)
			printf("; out of gamut on %.0f%% of the range, negative channels "
				"clamped to 0 (lowest %.4g at g = %.1f)\n",
				100 * x->base.clamped, x->base.rgb_min,
				x->base.rgb_min_gamma);
		else
			printf("; in gamut\n");
		print_energy(stdout, "    ", x);
	}
}

/*
 * The glossy coat's roughness for its -g reading, and the 20° reading of
 * the first surface for the material's comment.
 */
static int
resolve_coat(struct options *o, double *g20)
{
	const meter_instrument *d20 = meter_instrument_find("d523-20");
	err_rec e;

	err_clear(&e);
	if (o->coat == 2 && o->gloss_ins != NULL &&
	    coat_alpha_for_gloss(o->ior, o->gloss_ins, o->gloss, &o->alpha, &e)
	    != ERR_OK) {
		err_prefix(&e, "-g%.0f", o->gloss_ins->geom.theta);
		return tool_fail(prog, &e);
	}
	if (coat_surface_gloss(o->coat == 1 ? COAT_MIRROR : COAT_GLOSSY, o->ior,
	    o->alpha, d20, g20, &e) != ERR_OK)
		return tool_fail(prog, &e);
	return 0;
}

int
main(int argc, char **argv)
{
	struct options o;
	struct result *res = NULL;
	flop_set set, chosen;
	lab_space sp;
	err_rec e;
	char **files;
	int nfiles, rc, i, nr = 0, kind;
	double coat_gloss = 0;

	if ((rc = parse_options(argc, argv, &o, &files, &nfiles)) != 0)
		return rc == TOOL_DONE ? tool_close_stdout(prog) : rc;
	err_clear(&e);
	flop_set_init(&set);
	if (nfiles == 0)
		rc = read_input("-", &o, &set);
	for (i = 0; i < nfiles && rc == 0; i++)
		rc = read_input(files[i], &o, &set);
	free(files);
	if (rc == 0)
		rc = choose_white(&o, &set);
	if (rc == 0 && lab_space_init(&sp, o.white, o.primaries, &e) != ERR_OK)
		rc = tool_fail(prog, &e);
	if (rc != 0) {
		flop_set_free(&set);
		return rc;
	}
	/* filtered view, results per sample and interpolant */
	chosen = set;
	chosen.n = 0;
	for (i = 0; i < set.n; i++)
		if (selected(&o, &set.s[i])) {
			if (chosen.n != i)
				chosen.s[chosen.n] = set.s[i];
			chosen.n++;
		}
	if (chosen.n == 0) {
		fprintf(stderr, "%s: no sample matches the -select/-exclude patterns and "
			"-illum angles\n", prog);
		flop_set_free(&set);
		return 1;
	}
	res = calloc((size_t)chosen.n * FLOP_NKINDS, sizeof *res);
	if (res == NULL) {
		fprintf(stderr, "%s: out of memory\n", prog);
		flop_set_free(&set);
		return 2;
	}
	if (o.output != NULL && o.mat_name != NULL && chosen.n > 1) {
		fprintf(stderr, "%s: -M: %d samples, one material name (choose "
			"one with -select or -illum)\n", prog, chosen.n);
		rc = 1;
	}
	if (rc == 0 && o.coat)
		rc = resolve_coat(&o, &coat_gloss);
	for (i = 0; i < chosen.n && rc == 0; i++)
		for (kind = 0; kind < o.nkinds && rc == 0; kind++) {
			res[nr].coat_gloss = coat_gloss;
			rc = fit_one(&o, &sp, &chosen.s[i], o.kinds[kind], &res[nr++]);
		}
	if (rc == 0 && o.output != NULL) {
		rc = write_materials(&o, res, nr);
	} else if (rc == 0) {
		if (o.summary)
			rc = print_summary(&o, res, nr);
		else if (o.curve_step > 0)
			print_curves(&o, res, nr);
		else if (o.polar)
			print_polar(&o, res, nr);
		else if (o.human)
			print_human(&o, res, nr);
		else
			print_tsv(res, nr);
	}
	if (rc == 0)
		rc = tool_close_stdout(prog);
	free(res);
	flop_set_free(&set);
	return rc;
}
