/*
 * tool.h -- what the tool mains share: option helpers that print and
 * return an exit status, the material options common to glossmeter and
 * glossfit, and the checked end of standard output.
 */
#ifndef GONIO_TOOL_H
#define GONIO_TOOL_H

#include <stdio.h>

#include "base/afile.h"
#include "base/err.h"
#include "meter/meter.h"
#include "models/brdf.h"
#include "render/render.h"
#include "tool_opt.h"

/* Print "prog: msg" for e; return its exit status. */
int tool_fail(const char *prog, const err_rec *e);

/* Close standard output and check it; returns 0 or 2 (with a message). */
int tool_close_stdout(const char *prog);

/* The argument after argv[*i] (advancing *i), or NULL after a message. */
const char *tool_next(const char *prog, int argc, char **argv, int *i);

/* Material options: -m model, -d r g b, -s spec, -r rough, -ry rough_y,
 * -p name value, -metal.  Parsed raw, resolved once the model is known. */
#define TOOL_MAX_PSET 8
typedef struct tool_material {
	const char *model;
	double colour[3];
	int have_colour;
	double spec;
	int have_spec;
	double rough, rough_y;
	int have_rough, have_rough_y;
	const char *pname[TOOL_MAX_PSET];
	double pvalue[TOOL_MAX_PSET];
	int npset;
	int metal;
} tool_material;

void tool_material_init(tool_material *tm, const char *default_model);
/* The material options as a table of TOOL_MATERIAL_OPTS entries and the
 * end, written to out; they fill *cur, which may change while parsing
 * (glossfit -like). */
#define TOOL_MATERIAL_OPTS 7
void tool_material_opts(tool_material **cur, tool_opt *out);
/* A TOOL_CALL for -b budget: model evaluations per reading, into the
 * long at o->dest. */
int tool_opt_budget(const tool_opt *o, char **arg, err_rec *e);

/* Build the instance; ERR_INPUT with a message for unknown names. */
int tool_material_make(const tool_material *tm, brdf_inst *b, err_rec *e);

/* The instruments of a comma-separated list (ids in any case), at most
 * max; what (the option) names the list in messages.  With custom, the
 * word "custom" is taken and stands as NULL. */
int tool_instruments(const char *what, const char *list, int custom,
	const meter_instrument **out, int max, int *n, err_rec *e);

/* -list of glossmeter and glossfit: the instruments with their
 * geometry, then the models with their parameters. */
void tool_list(FILE *fp);

/*
 * Geometry generators (revolve, psurf): expressions of the parameters
 * (t, or s and t) in the .cal language, with -e and -f definitions and
 * function files looked up in RAYPATH.
 */
#define TOOL_GEN_MAX 3
typedef struct tool_gen {
	struct cal_prog *prog;
	struct cal_state *st;
	int param[2];           /* externals: the parameters */
	int nparam;
	int var[TOOL_GEN_MAX];  /* the expressions, as variables */
	const char *name[TOOL_GEN_MAX]; /* and their names, for messages */
	int nexpr;
	const char *tool;       /* prints the program's warnings, when set */
} tool_gen;

/* A program with the library, the parameters declared and RAYPATH set. */
int tool_gen_init(tool_gen *g, const char *const *params, int nparam,
	err_rec *e);
/* The generators' options as a table of TOOL_GEN_OPTS entries and the
 * end, written to out: -e expr and -f file (loaded into g's program in
 * their order), -translate dx dy dz (into off), -smooth (sets *smooth;
 * smooth_help says what it does), and the old names -t and -s. */
#define TOOL_GEN_OPTS 6
void tool_gen_opts(tool_gen *g, double off[3], int *smooth,
	const char *smooth_help, tool_opt *out);
/* The material and the name of the output must be words a scene reader
 * reads back (radw_check_word). */
int tool_gen_names(const char *material, const char *name, err_rec *e);
/*
 * The start both generators share: g's program with the parameters, the
 * option table (opts: TOOL_GEN_OPTS + 1 entries, the cmd's shared table),
 * the command line and the material and name operands (argv[1], argv[2]).
 * When the command line ends the run (help, a usage error) g is freed and
 * *done is the exit status; else *done is -1 and the status says whether
 * to go on (on an error g is for the caller to free).
 */
typedef struct tool_gen_start {
	const tool_cmd *cmd;
	const char *const *params;
	int nparam;
	double *off;
	int *smooth;
	const char *smooth_help;
	tool_opt *opts;
} tool_gen_start;
int tool_gen_begin(tool_gen *g, const tool_gen_start *start, int argc,
	char **argv, int *done, err_rec *e);
/* Add the expressions (named for messages; the names must outlive g),
 * link, make the state. */
int tool_gen_finish(tool_gen *g, const char *const *exprs,
	const char *const *names, int nexpr, err_rec *e);
/* Evaluate every expression at the parameter values; an error names the
 * expression and the values. */
int tool_gen_eval(tool_gen *g, const double *params, double *out,
	err_rec *e);
void tool_gen_free(tool_gen *g);

/* The folders searched for .cal files, ':'-separated: RAYPATH (the current
 * folder when unset or empty), then the suite's installed cal folder. */
const char *tool_raypath(void);

/*
 * Remove the temporaries of b (the run's outputs, owned by main) when
 * SIGINT, SIGTERM or SIGHUP ends the run (tool_out.c).
 */
void tool_guard_outputs(afile_batch *b);

/*
 * Run fn(argc, argv) in a thread whose stack holds a .cal evaluation at
 * the default limits (cal_stack_bytes) plus a megabyte for the tool, so
 * that the stack limit of the shell (ulimit -s) does not decide what .cal
 * input works; return fn's exit status (2 when no thread can be made).
 */
int tool_run_with_cal_stack(const char *prog, int (*fn)(int, char **),
	int argc, char **argv);

/* The command line "name args..." (argv[1] on) as one line, words with
 * blanks or shell characters quoted, line breaks and quotes made '?'
 * (malloc'ed; NULL when out of memory). */
char *tool_command_line(const char *name, int argc, char **argv);

/* vtrace's rendering options (into ro), -t (seconds into *report) and
 * rpict's options read and ignored, as TOOL_RENDER_OPTS entries and the
 * end, written to out. */
#define TOOL_RENDER_OPTS 30
void tool_render_opts(render_opts *ro, double *report, tool_opt *out);

#endif
