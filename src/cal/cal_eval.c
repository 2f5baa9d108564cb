/*
 * cal_eval.c -- evaluation states and the tree evaluator.
 *
 * Evaluation allocates nothing: argument slots come from a stack sized when
 * the state is made (deepest call chain times the most parameters).  The C
 * stack is bounded too: entering a body adds its height to st->frames, and
 * the call depth is counted, both checked against cal_limits.  After the
 * first error (st->fault) every call returns at once, so even a runaway
 * tree recursion unwinds in linear time.
 */
#include "cal_int.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void
fault_vat(cal_state *st, int code, int file, int line, const char *fmt,
	va_list ap)
{
	if (st->fault)
		return;
	st->fault = code;
	st->fault_file = file;
	st->fault_line = line;
	vsnprintf(st->fault_msg, sizeof st->fault_msg, fmt, ap);
}

void
cal_fault(cal_state *st, int code, const cal_node *n, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	fault_vat(st, code, n != NULL ? n->file : -1, n != NULL ? n->line : 0,
		fmt, ap);
	va_end(ap);
}

/* A limit hit on entering a definition: located at the definition. */
static __attribute__((noinline, cold, format(printf, 4, 5))) void
fault_def(cal_state *st, const cal_def *d, const cal_node *n,
	const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	if (d != NULL)
		fault_vat(st, ERR_LIMIT, d->file, d->line, fmt, ap);
	else
		fault_vat(st, ERR_LIMIT, n->file, n->line, fmt, ap);
	va_end(ap);
}

static __attribute__((noinline, cold)) void
compute_error(cal_state *st, const cal_node *n, const char *what, double x)
{
	cal_fault(st, CAL_ERR_COMPUTE, n, "compute error: %s (%.6g)", what, x);
}

/*
 * Enter a body of the given height and node count (d its definition, NULL
 * for an argument, whose nodes its caller's count includes); 0 when a
 * limit stops evaluation.
 */
static int
enter(cal_state *st, const cal_node *n, const cal_def *d, int height,
	long size)
{
	const cal_limits *lim = &st->prog->lim;
	const char *name = d != NULL ? st->prog->syms[d->sym].name : "argument";

	if (st->depth >= lim->max_call_depth) {
		fault_def(st, d, n, "recursion too deep in '%s' (more than %d "
			"nested calls)", name, lim->max_call_depth);
		return 0;
	}
	if (st->frames + height > lim->max_eval_frames) {
		fault_def(st, d, n, "evaluation nested too deeply in '%s'", name);
		return 0;
	}
	if (size > lim->max_eval_work - st->work) {
		fault_def(st, d, n, "evaluation budget exceeded in '%s' (more than "
			"%ld operations in one evaluation)", name, lim->max_eval_work);
		return 0;
	}
	st->depth++;
	st->frames += height;
	st->work += size;
	return 1;
}

static void
leave(cal_state *st, int height)
{
	st->depth--;
	st->frames -= height;
}

static double
eval_var(cal_state *st, const cal_node *n)
{
	const cal_def *d = &st->prog->defs[n->index];
	cal_cache *c = &st->cache[n->index];
	double v;

	if (st->fault)
		return 0.0;
	if (c->stamp == st->clock + 1) {
		cal_fault(st, ERR_INPUT, n, "variable '%s' depends on itself",
			st->prog->syms[d->sym].name);
		return 0.0;
	}
	if (!enter(st, n, d, d->height, d->size))
		return 0.0;
	c->stamp = st->clock + 1;
	st->stats.var_evals++;
	v = cal_eval(st, NULL, d->body);
	leave(st, d->height);
	c->value = v;
	c->stamp = st->fault ? 0 : st->clock;
	return v;
}

/* First use of a lazy argument: evaluate it where the call was written. */
static double
force(cal_state *st, const cal_frame *fr, int i, const cal_node *n)
{
	const cal_node *a = fr->args[i];
	double v;

	if (st->fault)
		return 0.0;
	if (!enter(st, n, NULL, a->height, 0))
		return 0.0;
	v = cal_eval(st, fr->caller, a);
	leave(st, a->height);
	fr->vals[i] = v;
	fr->done[i] = 1;
	return v;
}

/*
 * Call definition def with the argument expressions args (those of n, a
 * call or a call of a function argument), evaluated in frame fr.
 */
static double
call_user(cal_state *st, const cal_frame *fr, const cal_node *n, int def)
{
	const cal_def *d = &st->prog->defs[def];
	int np = d->nparams, i;
	size_t base = st->sp;
	cal_frame f;
	double v;

	if (st->fault)
		return 0.0;
	if (base + (size_t)np > st->cap) {
		fault_def(st, d, n, "recursion too deep in '%s'",
			st->prog->syms[d->sym].name);
		return 0.0;
	}
	st->sp = base + (size_t)np;
	f.caller = fr;
	f.args = n->kid;
	f.vals = st->stack + base;
	f.done = st->done + base;
	for (i = 0; i < np; i++) {
		if (i < 64 && (d->strict & ((uint64_t)1 << i))) {
			f.vals[i] = cal_eval(st, fr, n->kid[i]);
			f.done[i] = 1;
		} else {
			f.done[i] = 0;
		}
	}
	if (!enter(st, n, d, d->height, d->size)) {
		st->sp = base;
		return 0.0;
	}
	st->stats.calls++;
	v = cal_eval(st, &f, d->body);
	leave(st, d->height);
	st->sp = base;
	return v;
}

/*
 * The definition a call of a function argument reaches: the argument
 * expression of the frame's call, followed up the callers while it is a
 * parameter passed on; -1 after a fault.
 */
static __attribute__((noinline)) int
function_arg(cal_state *st, const cal_frame *fr, const cal_node *n)
{
	const cal_node *a = NULL;
	const cal_def *d;
	int i = n->index;

	if (st->fault)
		return -1;
	while (fr != NULL && fr->args != NULL) {
		a = fr->args[i];
		if (a->op != CAL_OP_FPARAM)
			break;
		i = a->index;
		fr = fr->caller;
	}
	if (fr == NULL || fr->args == NULL || a == NULL || a->op != CAL_OP_FREF) {
		cal_fault(st, ERR_INPUT, n, "a function argument was given a number");
		return -1;
	}
	d = &st->prog->defs[a->index];
	if (n->nkid < d->nparams) {
		cal_fault(st, ERR_INPUT, n, "function '%s' takes %d argument%s, %d "
			"given", st->prog->syms[d->sym].name, d->nparams,
			d->nparams == 1 ? "" : "s", n->nkid);
		return -1;
	}
	return a->index;
}

static double
eval_select(cal_state *st, const cal_frame *fr, const cal_node *n)
{
	double x = cal_eval(st, fr, n->kid[0]);
	int count = n->nkid - 1;

	/* as Radiance: index -0.5 still rounds to 0 */
	if (!(x >= -0.5 && x < count + 0.5)) {
		if (!st->fault)
			compute_error(st, n, "select index out of range", x);
		return 0.0;
	}
	{
		int k = (int)(x + 0.5);

		return k == 0 ? (double)count : cal_eval(st, fr, n->kid[k]);
	}
}

static double
eval_builtin(cal_state *st, const cal_frame *fr, const cal_node *n)
{
	double x = cal_eval(st, fr, n->kid[0]), y, z;
	int i;

	switch (n->fn) {
	case CAL_FN_MIN:
		for (i = 1; i < n->nkid; i++) {
			y = cal_eval(st, fr, n->kid[i]);
			if (y < x)
				x = y;
		}
		return x;
	case CAL_FN_MAX:
		for (i = 1; i < n->nkid; i++) {
			y = cal_eval(st, fr, n->kid[i]);
			if (y > x)
				x = y;
		}
		return x;
	case CAL_FN_SQRT:
		if (x < 0.0) {
			compute_error(st, n, "sqrt of a negative number", x);
			return 0.0;
		}
		return sqrt(x);
	case CAL_FN_EXP:
		y = exp(x);
		if (!isfinite(y)) {
			compute_error(st, n, "exp overflow", x);
			return 0.0;
		}
		return y;
	case CAL_FN_LOG:
	case CAL_FN_LOG10:
		if (!(x > 0.0)) {
			compute_error(st, n, "log of a number <= 0", x);
			return 0.0;
		}
		return n->fn == CAL_FN_LOG ? log(x) : log10(x);
	case CAL_FN_SIN:
		return sin(x);
	case CAL_FN_COS:
		return cos(x);
	case CAL_FN_TAN:
		return tan(x);
	case CAL_FN_ASIN:
	case CAL_FN_ACOS:
		if (!(x >= -1.0 && x <= 1.0)) {
			compute_error(st, n, n->fn == CAL_FN_ASIN ?
				"asin argument outside [-1, 1]" :
				"acos argument outside [-1, 1]", x);
			return 0.0;
		}
		return n->fn == CAL_FN_ASIN ? asin(x) : acos(x);
	case CAL_FN_ATAN:
		return atan(x);
	case CAL_FN_ATAN2:
		/* atan2(0, 0) is 0, as C and Radiance have it */
		return atan2(x, cal_eval(st, fr, n->kid[1]));
	case CAL_FN_FLOOR:
		return floor(x);
	case CAL_FN_CEIL:
		return ceil(x);
	case CAL_FN_RAND:
		y = cal_rand(x);
		if (!isfinite(y)) {
			compute_error(st, n, "rand argument too large", x);
			return 0.0;
		}
		return y;
	case CAL_FN_ERF:
		return erf(x);
	case CAL_FN_ERFC:
		return erfc(x);
	case CAL_FN_NOISE3:
	case CAL_FN_NOISE3X:
	case CAL_FN_NOISE3Y:
	case CAL_FN_NOISE3Z:
	case CAL_FN_FNOISE3:
		y = cal_eval(st, fr, n->kid[1]);
		z = cal_eval(st, fr, n->kid[2]);
		/* the lattice cell must be an int, as in Radiance */
		if (!(fabs(x) < 2147483647.0 && fabs(y) < 2147483647.0 &&
		    fabs(z) < 2147483647.0)) {
			compute_error(st, n, "noise argument too large",
				fmax(fabs(x), fmax(fabs(y), fabs(z))));
			return 0.0;
		}
		if (n->fn == CAL_FN_NOISE3)
			return cal_noise3(x, y, z);
		if (n->fn == CAL_FN_FNOISE3)
			return cal_fnoise3(x, y, z);
		return cal_noise3_partial(x, y, z, n->fn - CAL_FN_NOISE3X);
	case CAL_FN_ARG:
		if (!(x > -0.5 && x < st->nargs + 0.5)) {
			compute_error(st, n, "no such argument for arg()", x);
			return 0.0;
		}
		i = (int)(x + 0.5);
		return i == 0 ? (double)st->nargs : st->args[i - 1];
	default:
		cal_fault(st, ERR_INPUT, n, "internal error: unknown built-in %d", n->fn);
		return 0.0;
	}
}

static double
eval_pow(cal_state *st, const cal_node *n, double x, double y)
{
	double v;

	if (x < 0.0 && y != floor(y)) {
		compute_error(st, n, "negative number to a fractional power", x);
		return 0.0;
	}
	if (x == 0.0 && y < 0.0) {
		compute_error(st, n, "zero to a negative power", y);
		return 0.0;
	}
	v = pow(x, y);
	if (!isfinite(v)) {
		compute_error(st, n, "power overflow", y);
		return 0.0;
	}
	return v;
}

/* Cold paths stay out of line so the recursive frame stays small. */
#define COLD __attribute__((noinline, cold))

static COLD double
eval_bad(cal_state *st, const cal_node *n)
{
	char msg[300];

	if (n->op == CAL_OP_BAD) {
		cal_describe_bad(st->prog, n, msg, sizeof msg);
		cal_fault(st, ERR_INPUT, n, "%s", msg);
	} else if (n->op == CAL_OP_FREF || n->op == CAL_OP_FPARAM) {
		cal_fault(st, ERR_INPUT, n, "a function argument used as a number");
	} else {
		cal_fault(st, ERR_INPUT, n, "internal error: unlinked expression");
	}
	return 0.0;
}

/* Leaves (about half of all nodes) are read without a recursive call. */
#define EVAL(k) ((k)->op == CAL_OP_CONST ? (k)->value : \
	(k)->op == CAL_OP_PARAM_STRICT ? fr->vals[(k)->index] : \
	(k)->op == CAL_OP_EXT ? st->ext[(k)->index] : cal_eval(st, fr, (k)))

double
cal_eval(cal_state *st, const cal_frame *fr, const cal_node *n)
{
	double a, b;

	switch (n->op) {
	case CAL_OP_CONST:
		return n->value;
	case CAL_OP_PARAM_STRICT:
		return fr->vals[n->index];
	case CAL_OP_PARAM:
		if (fr->done[n->index])
			return fr->vals[n->index];
		return force(st, fr, n->index, n);
	case CAL_OP_EXT:
		return st->ext[n->index];
	case CAL_OP_VAR:
		if (st->cache[n->index].stamp == st->clock)
			return st->cache[n->index].value;
		return eval_var(st, n);
	case CAL_OP_CALL:
		return call_user(st, fr, n, n->index);
	case CAL_OP_PCALL: {
		int def = function_arg(st, fr, n);

		return def < 0 ? 0.0 : call_user(st, fr, n, def);
	}
	case CAL_OP_BUILTIN:
		return eval_builtin(st, fr, n);
	case CAL_OP_IF:
		return EVAL(n->kid[0]) > 0.0 ?
			EVAL(n->kid[1]) : EVAL(n->kid[2]);
	case CAL_OP_SELECT:
		return eval_select(st, fr, n);
	case CAL_OP_NEG:
		return -EVAL(n->kid[0]);
	case CAL_OP_ADD:
		a = EVAL(n->kid[0]);
		return a + EVAL(n->kid[1]);
	case CAL_OP_SUB:
		a = EVAL(n->kid[0]);
		return a - EVAL(n->kid[1]);
	case CAL_OP_MUL:
		a = EVAL(n->kid[0]);
		return a * EVAL(n->kid[1]);
	case CAL_OP_DIV:
		a = EVAL(n->kid[0]);
		b = EVAL(n->kid[1]);
		if (b == 0.0) {
			if (!st->fault)
				compute_error(st, n, "division by zero", a);
			return 0.0;
		}
		return a / b;
	case CAL_OP_POW:
		a = EVAL(n->kid[0]);
		b = EVAL(n->kid[1]);
		if (st->fault)
			return 0.0;
		return eval_pow(st, n, a, b);
	default:
		return eval_bad(st, n);
	}
}

/* ---- states ---------------------------------------------------------- */

int
cal_state_alloc(cal_state *st, const cal_prog *prog, err_rec *err)
{
	size_t per = prog->max_params > 0 ? (size_t)prog->max_params : 1;

	memset(st, 0, sizeof *st);
	st->prog = prog;
	st->clock = 2;
	st->cap = per * ((size_t)prog->lim.max_call_depth + 1);
	st->ext = calloc((size_t)prog->next + 1, sizeof *st->ext);
	st->cache = calloc((size_t)prog->ndefs + 1, sizeof *st->cache);
	st->stack = calloc(st->cap, sizeof *st->stack);
	st->done = calloc(st->cap, 1);
	if (!st->ext || !st->cache || !st->stack || !st->done) {
		cal_state_release(st);
		return err_set(err, ERR_NOMEM, "out of memory for an evaluation state");
	}
	return ERR_OK;
}

void
cal_state_release(cal_state *st)
{
	free(st->ext);
	free(st->cache);
	free(st->stack);
	free(st->done);
	st->ext = NULL;
	st->cache = NULL;
	st->stack = NULL;
	st->done = NULL;
}

cal_state *
cal_state_new(const cal_prog *prog, err_rec *err)
{
	cal_state *st;

	if (!prog->linked) {
		err_set(err, ERR_INPUT, "program is not linked");
		return NULL;
	}
	st = malloc(sizeof *st);
	if (st == NULL) {
		err_set(err, ERR_NOMEM, "out of memory for an evaluation state");
		return NULL;
	}
	if (cal_state_alloc(st, prog, err) < 0) {
		free(st);
		return NULL;
	}
	return st;
}

void
cal_state_free(cal_state *st)
{
	if (st == NULL)
		return;
	cal_state_release(st);
	free(st);
}

void
cal_state_new_ray(cal_state *st)
{
	st->clock += 2;
}

void
cal_state_set(cal_state *st, int ext, double value)
{
	if (ext < 0 || ext >= st->prog->next)
		return;
	st->ext[ext] = value;
	st->clock += 2;
}

void
cal_state_set_args(cal_state *st, const double *args, int nargs)
{
	st->args = args;
	st->nargs = args != NULL && nargs > 0 ? nargs : 0;
	st->clock += 2;
}

void
cal_state_stats(const cal_state *st, cal_stats *out)
{
	*out = st->stats;
}

/* Ready for a top-level evaluation: no fault, nothing in use. */
void
cal_state_reset(cal_state *st)
{
	st->fault = 0;
	st->depth = 0;
	st->frames = 0;
	st->work = 0;
	st->sp = 0;
}

/* Turn the outcome of one top-level evaluation into a status. */
int
cal_state_result(cal_state *st, double v, double *result, err_rec *err)
{
	int code = st->fault;

	st->depth = 0;
	st->frames = 0;
	st->work = 0;
	st->sp = 0;
	if (code == 0 && !isfinite(v)) {
		code = CAL_ERR_COMPUTE;
		snprintf(st->fault_msg, sizeof st->fault_msg,
			"compute error: result is not finite");
		st->fault_file = -1;
		st->fault_line = 0;
	}
	st->fault = 0;
	if (code != 0) {
		/* a variable left half-evaluated must be computed afresh */
		st->clock += 2;
		return err_set_at(err, code, cal_file_name(st->prog, st->fault_file),
			st->fault_line, "%s", st->fault_msg);
	}
	*result = v;
	return ERR_OK;
}

int
cal_call(cal_state *st, int fn, const double *args, int nargs, double *result,
	err_rec *err)
{
	const cal_prog *prog = st->prog;
	const cal_def *d;
	cal_frame f;
	int i;

	if (fn < 0 || fn >= prog->ndefs || !prog->defs[fn].is_func)
		return err_set(err, ERR_INPUT, "bad function handle %d", fn);
	d = &prog->defs[fn];
	if (nargs < d->nparams)
		return err_set(err, ERR_INPUT, "function '%s' takes %d arguments, %d "
			"given", prog->syms[d->sym].name, d->nparams, nargs);
	if ((size_t)d->nparams > st->cap)
		return err_set(err, ERR_LIMIT, "too many arguments");
	for (i = 0; i < d->nparams; i++) {
		st->stack[i] = args[i];
		st->done[i] = 1;
	}
	st->sp = (size_t)d->nparams;
	f.caller = NULL;
	f.args = NULL;
	f.vals = st->stack;
	f.done = st->done;
	st->depth = 1;
	st->frames = d->height;
	st->work = d->size;
	st->stats.calls++;
	return cal_state_result(st, cal_eval(st, &f, d->body), result, err);
}

int
cal_eval_var(cal_state *st, int var, double *result, err_rec *err)
{
	const cal_prog *prog = st->prog;
	cal_node ref;

	if (var < 0 || var >= prog->ndefs || prog->defs[var].is_func)
		return err_set(err, ERR_INPUT, "bad variable handle %d", var);
	if (prog->defs[var].body->op == CAL_OP_CONST) {   /* folded */
		*result = prog->defs[var].body->value;
		return ERR_OK;
	}
	if (st->cache[var].stamp == st->clock) {
		*result = st->cache[var].value;
		return ERR_OK;
	}
	memset(&ref, 0, sizeof ref);
	ref.op = CAL_OP_VAR;
	ref.index = var;
	ref.file = prog->defs[var].file;
	ref.line = prog->defs[var].line;
	return cal_state_result(st, cal_eval(st, NULL, &ref), result, err);
}

int
cal_eval_expr(const cal_prog *prog, cal_state *st, const char *text,
	double *result, err_rec *err)
{
	cal_node *n = NULL;
	const cal_node *bad;
	int rc;

	if (st->prog != prog)
		return err_set(err, ERR_INPUT, "state belongs to another program");
	if (!prog->linked)
		return err_set(err, ERR_INPUT, "program is not linked");
	rc = cal_parse_expr(prog, text, strlen(text), &n, err);
	if (rc < 0)
		return rc;
	rc = cal_resolve(prog, n, NULL);
	if (rc < 0) {
		cal_node_free(NULL, n);
		return err_set(err, rc, "out of memory");
	}
	bad = cal_find_bad(prog, n);
	if (bad != NULL) {
		rc = cal_report_bad(prog, bad, err);
		cal_node_free(NULL, n);
		return rc;
	}
	/* an expression has no parameters; cap its height like a body's */
	st->frames = cal_node_height(n);
	st->work = cal_node_count(n);
	rc = cal_state_result(st, cal_eval(st, NULL, n), result, err);
	cal_node_free(NULL, n);
	return rc;
}
