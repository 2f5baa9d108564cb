/*
 * tool_gen.c -- what the geometry generators share: their expressions in
 * the .cal language, evaluated at parameter values, their options, and
 * the header line of their output.
 */
#include "tool.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cal/cal.h"
#include "radout/radw.h"

int
tool_gen_init(tool_gen *g, const char *const *params, int nparam,
	err_rec *e)
{
	int i, rc;

	memset(g, 0, sizeof *g);
	g->prog = cal_prog_new(NULL, e);
	if (g->prog == NULL)
		return e->code ? e->code : ERR_NOMEM;
	rc = cal_prog_set_path(g->prog, tool_raypath(), e);
	if (rc != ERR_OK)
		return rc;
	for (i = 0; i < nparam && i < 2; i++) {
		g->param[i] = cal_prog_external(g->prog, params[i], e);
		if (g->param[i] < 0)
			return g->param[i];
	}
	g->nparam = nparam;
	return ERR_OK;
}

/* -e expr and -f file, loaded in their order on the command line */
static int
gen_load(const tool_opt *o, char **arg, err_rec *e)
{
	tool_gen *g = o->dest;

	if (arg[0][1] == 'e')
		return cal_prog_load_string(g->prog, "-e expression", arg[1], e);
	return cal_prog_load_file(g->prog, arg[1], e);
}

void
tool_gen_opts(tool_gen *g, double off[3], int *smooth, const char *smooth_help,
	tool_opt *out)
{
	const tool_opt t[TOOL_GEN_OPTS] = {
		{ .name = "-e", .kind = TOOL_CALL, .nval = 1, .fn = gen_load,
		  .dest = g, .metavar = "expr", .help = "Definitions in the .cal "
		  "language (repeatable)." },
		{ .name = "-f", .kind = TOOL_CALL, .nval = 1, .fn = gen_load,
		  .dest = g, .metavar = "file", .help = "A .cal file of "
		  "definitions, looked up in RAYPATH (repeatable)." },
		{ .name = "-translate", .kind = TOOL_REAL, .nval = 3, .lo = -1e30,
		  .hi = 1e30, .dest = off, .metavar = "dx dy dz",
		  .help = "Translate the surface." },
		{ .name = "-smooth", .kind = TOOL_FLAG, .dest = smooth,
		  .help = smooth_help },
		{ .name = "-t", .kind = TOOL_OLD, .new_name = "-translate" },
		{ .name = "-s", .kind = TOOL_OLD, .new_name = "-smooth" },
	};
	int k;

	for (k = 0; k < TOOL_GEN_OPTS; k++)
		out[k] = t[k];
	memset(&out[k], 0, sizeof out[k]);
}

int
tool_gen_names(const char *material, const char *name, err_rec *e)
{
	/* the material is the modifier of every primitive written, the name
	   the start of each one's identifier */
	int rc = radw_check_word("material identifier", material, e);

	return rc != ERR_OK ? rc : radw_check_word("identifier", name, e);
}

int
tool_gen_begin(tool_gen *g, const tool_gen_start *start, int argc,
	char **argv, int *done, err_rec *e)
{
	char **ops = NULL;
	int rc, nops;

	*done = -1;
	if ((rc = tool_gen_init(g, start->params, start->nparam, e)) != ERR_OK)
		return rc;
	g->tool = start->cmd->prog;
	tool_gen_opts(g, start->off, start->smooth, start->smooth_help,
		start->opts);
	if ((rc = tool_parse(start->cmd, argc, argv, &ops, &nops)) != 0) {
		tool_gen_free(g);
		*done = rc == TOOL_DONE ? tool_close_stdout(start->cmd->prog) : rc;
		return ERR_OK;
	}
	free(ops);
	return tool_gen_names(argv[1], argv[2], e);
}

int
tool_gen_finish(tool_gen *g, const char *const *exprs,
	const char *const *names, int nexpr, err_rec *e)
{
	int i, rc;

	if (nexpr > TOOL_GEN_MAX)
		return err_set(e, ERR_INPUT, "too many expressions");
	for (i = 0; i < nexpr; i++) {
		char var[32], *text;
		size_t len = strlen(exprs[i]) + 40;

		if (strchr(exprs[i], ';') != NULL)
			return err_set(e, ERR_INPUT, "%s: ';' in expression '%s'",
				names[i], exprs[i]);
		text = malloc(len);
		if (text == NULL)
			return err_set(e, ERR_NOMEM, "out of memory");
		snprintf(var, sizeof var, "gen.expr%d", i);
		snprintf(text, len, "%s = %s;", var, exprs[i]);
		rc = cal_prog_load_string(g->prog, names[i], text, e);
		free(text);
		if (rc != ERR_OK)
			return rc;
	}
	if ((rc = cal_prog_link(g->prog, e)) != ERR_OK)
		return rc;
	for (i = 0; i < nexpr; i++) {
		char var[32];

		snprintf(var, sizeof var, "gen.expr%d", i);
		g->var[i] = cal_prog_variable(g->prog, var, e);
		if (g->var[i] < 0) {
			err_prefix(e, "%s", names[i]);
			return g->var[i];
		}
	}
	g->nexpr = nexpr;
	for (i = 0; i < nexpr; i++)
		g->name[i] = names[i];
	g->st = cal_state_new(g->prog, e);
	if (g->st == NULL)
		return e->code ? e->code : ERR_NOMEM;
	/* what the program noticed: extra arguments, redefinitions */
	for (i = 0; g->tool != NULL &&
	    i < (int)cal_prog_warning_count(g->prog); i++) {
		const err_rec *w = cal_prog_warning(g->prog, (size_t)i);

		fprintf(stderr, "%s: %s:%ld: warning: %s\n", g->tool, w->file,
			w->line, w->msg);
	}
	return ERR_OK;
}

int
tool_gen_eval(tool_gen *g, const double *params, double *out, err_rec *e)
{
	int i, rc;

	for (i = 0; i < g->nparam; i++)
		cal_state_set(g->st, g->param[i], params[i]);
	cal_state_new_ray(g->st);
	for (i = 0; i < g->nexpr; i++) {
		rc = cal_eval_var(g->st, g->var[i], &out[i], e);
		if (rc != ERR_OK) {
			if (g->nparam == 1)
				err_prefix(e, "%s at t = %.10g", g->name[i], params[0]);
			else
				err_prefix(e, "%s at s = %.10g, t = %.10g", g->name[i],
					params[0], params[1]);
			return rc;
		}
	}
	return ERR_OK;
}

void
tool_gen_free(tool_gen *g)
{
	cal_state_free(g->st);
	cal_prog_free(g->prog);
	memset(g, 0, sizeof *g);
}

typedef struct run_job {
	int (*fn)(int, char **);
	int argc;
	char **argv;
	int status;
} run_job;

static void *
run_thread(void *arg)
{
	run_job *j = arg;

	j->status = j->fn(j->argc, j->argv);
	return NULL;
}

int
tool_run_with_cal_stack(const char *prog, int (*fn)(int, char **), int argc,
	char **argv)
{
	run_job j = { fn, argc, argv, 2 };
	pthread_attr_t attr;
	pthread_t tid;
	int rc;

	if ((rc = pthread_attr_init(&attr)) != 0)
		goto fail;
	rc = pthread_attr_setstacksize(&attr, cal_stack_bytes(NULL) + (1u << 20));
	if (rc == 0)
		rc = pthread_create(&tid, &attr, run_thread, &j);
	pthread_attr_destroy(&attr);
	if (rc != 0)
		goto fail;
	pthread_join(tid, NULL);
	return j.status;
fail:
	fprintf(stderr, "%s: cannot start a thread for evaluation: %s\n", prog,
		strerror(rc));
	return 2;
}
