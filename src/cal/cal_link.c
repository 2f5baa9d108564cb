/*
 * cal_link.c -- resolve names, analyse dependencies, fold constants.
 *
 * After resolution every definition knows which definitions it refers to.
 * Two facts propagate backwards along those references (a breadth-first
 * pass over the reversed graph, so long chains cost no C stack):
 *   ray_dep  the value depends on externals or arg() -- never folded;
 *   bad      a reference error can be reached -- handles refuse it.
 * A parameter a function calls ("v1(1)" in rayinit.cal's dot(v1, v2))
 * takes a function: the call's argument must name one, and becomes a
 * reference to its definition.
 * Small functions that call no others are inlined where no argument
 * expression would be duplicated (an argument used more than once must be
 * a leaf), which keeps the lazy, at-most-once meaning of arguments.
 * Strictness (which parameters every evaluation of a body uses) lets calls
 * evaluate those arguments before the call instead of lazily.  Folding
 * replaces every subtree whose value cannot change by its value, evaluating
 * it with a scratch state; one that fails (say sqrt(-1)) stays, so the
 * error appears only if it is evaluated, as in Radiance.
 */
#include "cal_int.h"

#include <stdlib.h>
#include <string.h>

static cal_node *
kid_free_all(cal_prog *prog, cal_node *n)
{
	int i;

	for (i = 0; i < n->nkid; i++)
		cal_node_free(prog, n->kid[i]);
	n->nkid = 0;
	return n;
}

static void
make_bad(cal_prog *prog, cal_node *n, int kind, int expected)
{
	n->value = n->nkid;
	kid_free_all(prog, n);
	n->op = CAL_OP_BAD;
	n->fn = (unsigned char)kind;
	n->aux = expected;
}

static uint64_t
param_bit(int i)
{
	return i >= 0 && i < 64 ? (uint64_t)1 << i : 0;
}

/*
 * The arguments of a call to d at the positions of its function
 * parameters: a function's name becomes CAL_OP_FREF, a parameter of the
 * caller CAL_OP_FPARAM (passed on); anything else is refused.
 */
static void
resolve_function_args(const cal_prog *prog, cal_node *n, const cal_def *d,
	cal_prog *wprog)
{
	int i;

	for (i = 0; i < n->nkid && i < d->nparams; i++) {
		cal_node *k = n->kid[i];

		if (!(d->fparams & param_bit(i)))
			continue;
		if (k->op == CAL_OP_PARAM) {
			k->op = CAL_OP_FPARAM;
			continue;
		}
		if (k->op == CAL_OP_NAME && !k->aux && k->nkid == 0) {
			const cal_sym *ks = &prog->syms[k->index];

			if (ks->def >= 0 && prog->defs[ks->def].is_func) {
				k->op = CAL_OP_FREF;
				k->index = ks->def;
				continue;
			}
		}
		make_bad(wprog, k, CAL_BAD_NOT_FUNC_ARG, i + 1);
		k->index = n->index;
	}
}

/*
 * Which parameters of every function take a function: those it calls
 * ("v1(1)") and those it passes on to a function parameter of another
 * (interp_arr`'s f to interp_arr2`).  Read on the unresolved trees, to a
 * fixed point.
 */
static int
scan_fparams(const cal_prog *prog, const cal_node *n, uint64_t *mask)
{
	uint64_t before = *mask;
	int i;

	if (n->op == CAL_OP_PCALL)
		*mask |= param_bit(n->index);
	if (n->op == CAL_OP_NAME && n->aux && prog->syms[n->index].def >= 0) {
		const cal_def *d = &prog->defs[prog->syms[n->index].def];

		for (i = 0; d->is_func && i < n->nkid && i < d->nparams; i++)
			if ((d->fparams & param_bit(i)) &&
			    n->kid[i]->op == CAL_OP_PARAM)
				*mask |= param_bit(n->kid[i]->index);
	}
	for (i = 0; i < n->nkid; i++)
		scan_fparams(prog, n->kid[i], mask);
	return *mask != before;
}

static void
function_params(cal_prog *prog)
{
	int d, changed = 1;

	for (d = 0; d < prog->ndefs; d++)
		prog->defs[d].fparams = 0;
	while (changed) {
		changed = 0;
		for (d = 0; d < prog->ndefs; d++)
			if (prog->defs[d].is_func)
				changed |= scan_fparams(prog, prog->defs[d].body,
					&prog->defs[d].fparams);
	}
}

/*
 * Resolve the names of a tree in place.  wprog (the same program, or NULL)
 * receives extra-argument warnings and counts the nodes freed; with NULL
 * the program is only read.
 */
int
cal_resolve(const cal_prog *prog, cal_node *n, cal_prog *wprog)
{
	const cal_sym *sym;
	int i, rc, called, nargs;

	if (n->op == CAL_OP_NAME && n->aux && prog->syms[n->index].def >= 0 &&
	    prog->defs[prog->syms[n->index].def].fparams != 0)
		resolve_function_args(prog, n, &prog->defs[prog->syms[n->index].def],
			wprog);
	for (i = 0; i < n->nkid; i++) {
		rc = cal_resolve(prog, n->kid[i], wprog);
		if (rc < 0)
			return rc;
	}
	if (n->op != CAL_OP_NAME)
		return ERR_OK;
	sym = &prog->syms[n->index];
	called = n->aux;
	nargs = n->nkid;
	n->aux = 0;
	if (sym->def >= 0) {
		const cal_def *d = &prog->defs[sym->def];

		if (called && !d->is_func) {
			make_bad(wprog, n, CAL_BAD_NOT_FUNC, 0);
		} else if (!called && d->is_func) {
			make_bad(wprog, n, CAL_BAD_FUNC_AS_VAR, 0);
		} else if (!called) {
			n->op = CAL_OP_VAR;
			n->index = sym->def;
		} else if (nargs < d->nparams) {
			make_bad(wprog, n, CAL_BAD_FEW_ARGS, d->nparams);
		} else {
			if (nargs > d->nparams) {
				if (wprog != NULL && cal_add_warning(wprog, n->file, n->line,
				    "function '%s' takes %d argument%s, called with %d; "
				    "the extra ones are ignored", sym->name, d->nparams,
				    d->nparams == 1 ? "" : "s", nargs) < 0)
					return ERR_NOMEM;
				for (i = d->nparams; i < nargs; i++)
					cal_node_free(wprog, n->kid[i]);
				n->nkid = d->nparams;
			}
			n->op = CAL_OP_CALL;
			n->index = sym->def;
		}
		return ERR_OK;
	}
	if (sym->ext >= 0) {
		if (called)
			make_bad(wprog, n, CAL_BAD_EXT_CALLED, 0);
		else {
			n->op = CAL_OP_EXT;
			n->index = sym->ext;
		}
		return ERR_OK;
	}
	{
		const cal_builtin_info *b = cal_builtin_find(sym->name);

		if (b == NULL) {
			make_bad(wprog, n, called ? CAL_BAD_UNDEF_FUNC : CAL_BAD_UNDEF_VAR, 0);
		} else if (!called) {
			make_bad(wprog, n, CAL_BAD_FUNC_AS_VAR, 0);
		} else if (nargs < b->min_args || (b->max_args >= 0 && nargs > b->max_args)) {
			/* negative: "at least" */
			make_bad(wprog, n, CAL_BAD_FEW_ARGS,
				b->max_args < 0 ? -b->min_args : b->min_args);
		} else if (b->fn == CAL_FN_IF) {
			n->op = CAL_OP_IF;
		} else if (b->fn == CAL_FN_SELECT) {
			n->op = CAL_OP_SELECT;
		} else {
			n->op = CAL_OP_BUILTIN;
			n->fn = (unsigned char)b->fn;
		}
	}
	return ERR_OK;
}

long
cal_node_count(const cal_node *n)
{
	long count = 1;
	int i;

	for (i = 0; i < n->nkid; i++)
		count += cal_node_count(n->kid[i]);
	return count;
}

int
cal_node_height(cal_node *n)
{
	int i, h = 0;

	for (i = 0; i < n->nkid; i++) {
		int k = cal_node_height(n->kid[i]);

		if (k > h)
			h = k;
	}
	n->height = (unsigned short)(h + 1);
	return h + 1;
}

/* A reference error inside n or reachable from it. */
const cal_node *
cal_find_bad(const cal_prog *prog, const cal_node *n)
{
	int i;

	if (n->op == CAL_OP_BAD)
		return n;
	if ((n->op == CAL_OP_VAR || n->op == CAL_OP_CALL || n->op == CAL_OP_FREF) &&
	    prog->defs[n->index].bad != NULL)
		return prog->defs[n->index].bad;
	for (i = 0; i < n->nkid; i++) {
		const cal_node *b = cal_find_bad(prog, n->kid[i]);

		if (b != NULL)
			return b;
	}
	return NULL;
}

/* ---- dependency graph ----------------------------------------------- */

typedef struct graph {
	int *start;        /* CSR of references: refs[start[d] .. start[d+1]) */
	int *refs;
	int *rstart;       /* reversed */
	int *rrefs;
	char *direct_ray;
	const cal_node **direct_bad;
} graph;

static void
scan_refs(const cal_node *n, int *refs, int *count, char *ray, const cal_node **bad)
{
	int i;

	switch (n->op) {
	case CAL_OP_VAR:
	case CAL_OP_CALL:
	case CAL_OP_FREF:
		if (refs != NULL)
			refs[*count] = n->index;
		++*count;
		break;
	case CAL_OP_EXT:
		*ray = 1;
		break;
	case CAL_OP_BUILTIN:
		if (n->fn == CAL_FN_ARG)
			*ray = 1;
		break;
	case CAL_OP_BAD:
		if (*bad == NULL)
			*bad = n;
		break;
	default:
		break;
	}
	for (i = 0; i < n->nkid; i++)
		scan_refs(n->kid[i], refs, count, ray, bad);
}

static void
graph_free(graph *g)
{
	free(g->start);
	free(g->refs);
	free(g->rstart);
	free(g->rrefs);
	free(g->direct_ray);
	free(g->direct_bad);
}

static int
graph_build(const cal_prog *prog, graph *g)
{
	int nd = prog->ndefs, d, total = 0;
	int *fill;

	memset(g, 0, sizeof *g);
	g->start = calloc((size_t)nd + 1, sizeof *g->start);
	g->rstart = calloc((size_t)nd + 1, sizeof *g->rstart);
	g->direct_ray = calloc((size_t)nd + 1, 1);
	g->direct_bad = calloc((size_t)nd + 1, sizeof *g->direct_bad);
	if (!g->start || !g->rstart || !g->direct_ray || !g->direct_bad)
		return ERR_NOMEM;
	for (d = 0; d < nd; d++) {
		int c = 0;

		scan_refs(prog->defs[d].body, NULL, &c, &g->direct_ray[d],
			&g->direct_bad[d]);
		g->start[d] = total;
		total += c;
	}
	g->start[nd] = total;
	g->refs = malloc(((size_t)total + 1) * sizeof *g->refs);
	g->rrefs = malloc(((size_t)total + 1) * sizeof *g->rrefs);
	fill = calloc((size_t)nd + 1, sizeof *fill);
	if (!g->refs || !g->rrefs || !fill) {
		free(fill);
		return ERR_NOMEM;
	}
	for (d = 0; d < nd; d++) {
		int c = 0;
		char ray = 0;
		const cal_node *bad = NULL;

		scan_refs(prog->defs[d].body, g->refs + g->start[d], &c, &ray, &bad);
	}
	for (d = 0; d < total; d++)
		g->rstart[g->refs[d]]++;
	for (d = 0, total = 0; d <= nd; d++) {
		int c = g->rstart[d];

		g->rstart[d] = total;
		total += c;
	}
	for (d = 0; d < nd; d++) {
		int k;

		for (k = g->start[d]; k < g->start[d + 1]; k++) {
			int to = g->refs[k];

			g->rrefs[g->rstart[to] + fill[to]++] = d;
		}
	}
	free(fill);
	return ERR_OK;
}

/* Mark ray_dep and bad for every definition that reaches a source. */
static int
propagate(cal_prog *prog, const graph *g)
{
	int nd = prog->ndefs, head, tail, d;
	int *queue = malloc(((size_t)nd + 1) * sizeof *queue);

	if (queue == NULL)
		return ERR_NOMEM;
	head = tail = 0;
	for (d = 0; d < nd; d++) {
		prog->defs[d].ray_dep = g->direct_ray[d];
		if (g->direct_ray[d])
			queue[tail++] = d;
	}
	while (head < tail) {
		int k, from = queue[head++];

		for (k = g->rstart[from]; k < g->rstart[from + 1]; k++) {
			int r = g->rrefs[k];

			if (!prog->defs[r].ray_dep) {
				prog->defs[r].ray_dep = 1;
				queue[tail++] = r;
			}
		}
	}
	head = tail = 0;
	for (d = 0; d < nd; d++) {
		prog->defs[d].bad = g->direct_bad[d];
		if (g->direct_bad[d] != NULL)
			queue[tail++] = d;
	}
	while (head < tail) {
		int k, from = queue[head++];

		for (k = g->rstart[from]; k < g->rstart[from + 1]; k++) {
			int r = g->rrefs[k];

			if (prog->defs[r].bad == NULL) {
				prog->defs[r].bad = prog->defs[from].bad;
				queue[tail++] = r;
			}
		}
	}
	free(queue);
	return ERR_OK;
}

/* ---- inlining -------------------------------------------------------- */

enum { INLINE_MAX_NODES = 48, INLINE_PASSES = 4 };

static int
count_nodes(const cal_node *n, int cap)
{
	int i, c = 1;

	for (i = 0; i < n->nkid && c <= cap; i++)
		c += count_nodes(n->kid[i], cap);
	return c;
}

static int
has_call(const cal_node *n)
{
	int i;

	if (n->op == CAL_OP_CALL || n->op == CAL_OP_PCALL)
		return 1;
	for (i = 0; i < n->nkid; i++)
		if (has_call(n->kid[i]))
			return 1;
	return 0;
}

static int
has_bad(const cal_node *n)
{
	int i;

	if (n->op == CAL_OP_BAD)
		return 1;
	for (i = 0; i < n->nkid; i++)
		if (has_bad(n->kid[i]))
			return 1;
	return 0;
}

static int
param_uses(const cal_node *n, int p)
{
	int i, c = n->op == CAL_OP_PARAM && n->index == p;

	for (i = 0; i < n->nkid; i++)
		c += param_uses(n->kid[i], p);
	return c;
}

/* Cheap to evaluate twice and cached or constant: may be duplicated. */
static int
is_leaf(const cal_node *n)
{
	return n->op == CAL_OP_CONST || n->op == CAL_OP_EXT ||
		n->op == CAL_OP_PARAM || n->op == CAL_OP_VAR;
}

/* Copy of body with parameter i replaced by a copy of args[i]. */
static cal_node *
copy_subst(cal_prog *prog, const cal_node *body, cal_node *const *args)
{
	const cal_node *src = body;
	cal_node *n;
	int i;

	if (body->op == CAL_OP_PARAM && args != NULL)
		return copy_subst(prog, args[body->index], NULL);
	n = cal_node_new(&prog->nnodes, prog->lim.max_nodes, src->op, src->nkid);
	if (n == NULL)
		return NULL;
	memcpy(n, src, sizeof *n);
	for (i = 0; i < src->nkid; i++)
		n->kid[i] = NULL;
	for (i = 0; i < src->nkid; i++) {
		n->kid[i] = copy_subst(prog, src->kid[i], args);
		if (n->kid[i] == NULL) {
			cal_node_free(prog, n);
			return NULL;
		}
	}
	return n;
}

static cal_node *
inline_calls(cal_prog *prog, int self, cal_node *n, int *changed)
{
	const cal_def *d;
	cal_node *copy;
	int i;

	for (i = 0; i < n->nkid; i++)
		n->kid[i] = inline_calls(prog, self, n->kid[i], changed);
	if (n->op != CAL_OP_CALL || n->index == self)
		return n;
	d = &prog->defs[n->index];
	if (has_call(d->body) || count_nodes(d->body, INLINE_MAX_NODES) > INLINE_MAX_NODES)
		return n;
	for (i = 0; i < d->nparams; i++)
		if (!is_leaf(n->kid[i]) && param_uses(d->body, i) > 1)
			return n;
	/* the definitions' bad pointers may point into the arguments */
	for (i = 0; i < n->nkid; i++)
		if (has_bad(n->kid[i]))
			return n;
	copy = copy_subst(prog, d->body, n->kid);
	if (copy == NULL)
		return n;             /* out of nodes: the call stays */
	if (cal_node_height(copy) > prog->lim.max_depth / 2) {
		cal_node_free(prog, copy);
		return n;
	}
	cal_node_free(prog, n);
	*changed = 1;
	return copy;
}

static void
inline_small(cal_prog *prog)
{
	int pass, d, changed = 1;

	for (pass = 0; pass < INLINE_PASSES && changed; pass++) {
		changed = 0;
		for (d = 0; d < prog->ndefs; d++)
			prog->defs[d].body = inline_calls(prog, d, prog->defs[d].body,
				&changed);
	}
}

/* ---- strictness ------------------------------------------------------ */

static uint64_t
strict_of(const cal_prog *prog, const cal_node *n)
{
	uint64_t m = 0;
	int i;

	switch (n->op) {
	case CAL_OP_PARAM:
	case CAL_OP_PARAM_STRICT:
		return n->index < 64 ? (uint64_t)1 << n->index : 0;
	case CAL_OP_IF:
		return strict_of(prog, n->kid[0]) |
			(strict_of(prog, n->kid[1]) & strict_of(prog, n->kid[2]));
	case CAL_OP_SELECT:
		/* select(0, ..) evaluates no alternative */
		return strict_of(prog, n->kid[0]);
	case CAL_OP_PCALL:
		/* the function called is known only when it runs */
		return 0;
	case CAL_OP_CALL: {
		uint64_t callee = prog->defs[n->index].strict;

		for (i = 0; i < n->nkid && i < 64; i++)
			if (callee & ((uint64_t)1 << i))
				m |= strict_of(prog, n->kid[i]);
		return m;
	}
	default:
		for (i = 0; i < n->nkid; i++)
			m |= strict_of(prog, n->kid[i]);
		return m;
	}
}

static void
mark_strict_params(cal_node *n, uint64_t strict)
{
	int i;

	if (n->op == CAL_OP_PARAM && n->index < 64 &&
	    (strict & ((uint64_t)1 << n->index)))
		n->op = CAL_OP_PARAM_STRICT;
	for (i = 0; i < n->nkid; i++)
		mark_strict_params(n->kid[i], strict);
}

/*
 * Least fixed point from "nothing strict": every intermediate answer is a
 * safe under-estimate, so stopping early is harmless.
 */
static void
strictness(cal_prog *prog)
{
	int pass, d, changed = 1;

	for (d = 0; d < prog->ndefs; d++)
		prog->defs[d].strict = 0;
	for (pass = 0; pass < 16 && changed; pass++) {
		changed = 0;
		for (d = 0; d < prog->ndefs; d++) {
			cal_def *def = &prog->defs[d];
			uint64_t m;

			if (!def->is_func)
				continue;
			m = strict_of(prog, def->body);
			if (m != def->strict) {
				def->strict = m;
				changed = 1;
			}
		}
	}
	for (d = 0; d < prog->ndefs; d++)
		if (prog->defs[d].is_func)
			mark_strict_params(prog->defs[d].body, prog->defs[d].strict);
}

/* ---- folding --------------------------------------------------------- */

/* Whether n's value is the same in every state and every call. */
static int
fixed(const cal_prog *prog, const cal_node *n)
{
	int i;

	switch (n->op) {
	case CAL_OP_CONST:
		return 1;
	case CAL_OP_PARAM:
	case CAL_OP_PARAM_STRICT:
	case CAL_OP_EXT:
	case CAL_OP_BAD:
	case CAL_OP_NAME:
	case CAL_OP_PCALL:
	case CAL_OP_FREF:
	case CAL_OP_FPARAM:
		return 0;
	case CAL_OP_VAR:
		return !prog->defs[n->index].ray_dep && prog->defs[n->index].bad == NULL;
	case CAL_OP_CALL:
		if (prog->defs[n->index].ray_dep || prog->defs[n->index].bad != NULL)
			return 0;
		break;
	case CAL_OP_BUILTIN:
		if (n->fn == CAL_FN_ARG)
			return 0;
		break;
	default:
		break;
	}
	for (i = 0; i < n->nkid; i++)
		if (n->kid[i]->op != CAL_OP_CONST)
			return 0;
	return 1;
}

static cal_node *
fold(cal_prog *prog, cal_state *scratch, cal_node *n)
{
	int i;

	for (i = 0; i < n->nkid; i++)
		n->kid[i] = fold(prog, scratch, n->kid[i]);
	if (n->op == CAL_OP_IF && n->kid[0]->op == CAL_OP_CONST) {
		/* a known condition leaves only the chosen branch */
		int keep = n->kid[0]->value > 0 ? 1 : 2;
		cal_node *k = n->kid[keep];

		n->kid[keep] = NULL;
		for (i = 0; i < n->nkid; i++)
			if (n->kid[i] != NULL)
				cal_node_free(prog, n->kid[i]);
		n->nkid = 0;
		cal_node_free(prog, n);
		return k;
	}
	if (n->op != CAL_OP_CONST && fixed(prog, n)) {
		double v;

		cal_state_reset(scratch);
		scratch->work = cal_node_count(n);
		cal_state_new_ray(scratch);
		v = cal_eval(scratch, NULL, n);
		if (scratch->fault == 0 && v - v == 0) {
			kid_free_all(prog, n);
			n->op = CAL_OP_CONST;
			n->value = v;
			n->height = 1;
		}
		scratch->fault = 0;
	}
	return n;
}

/* ray_dep and bad of every definition from its current body. */
static int
analyse(cal_prog *prog)
{
	graph g;
	int rc = graph_build(prog, &g);

	if (rc == ERR_OK)
		rc = propagate(prog, &g);
	graph_free(&g);
	return rc;
}

int
cal_prog_link(cal_prog *prog, err_rec *err)
{
	cal_state scratch;
	int d, rc;

	if (prog->linked)
		return err_set(err, ERR_INPUT, "program is already linked");
	function_params(prog);
	for (d = 0; d < prog->ndefs; d++) {
		rc = cal_resolve(prog, prog->defs[d].body, prog);
		if (rc < 0)
			return err_set(err, rc, "out of memory");
	}
	for (d = 0; d < prog->ndefs; d++) {
		const cal_sym *sym = &prog->syms[prog->defs[d].sym];

		if (sym->ext >= 0 && cal_add_warning(prog, prog->defs[d].file,
		    prog->defs[d].line, "definition of '%s' hides the external "
		    "of that name", sym->name) < 0)
			return err_set(err, ERR_NOMEM, "out of memory");
	}
	rc = analyse(prog);
	if (rc < 0)
		return err_set(err, rc, "out of memory");
	for (d = 0; d < prog->ndefs; d++) {
		const cal_def *def = &prog->defs[d];

		if (def->is_const && def->ray_dep)
			return err_set_at(err, ERR_INPUT, cal_file_name(prog, def->file),
				def->line, "ray parameter used in constant expression "
				"'%s'", prog->syms[def->sym].name);
	}
	inline_small(prog);
	strictness(prog);
	for (d = 0; d < prog->ndefs; d++) {
		prog->defs[d].height = cal_node_height(prog->defs[d].body);
		prog->defs[d].size = cal_node_count(prog->defs[d].body);
	}
	/* from here on evaluation works: fold with a scratch state */
	prog->linked = 1;
	rc = cal_state_alloc(&scratch, prog, err);
	if (rc < 0) {
		prog->linked = 0;
		return rc;
	}
	for (d = 0; d < prog->ndefs; d++)
		prog->defs[d].body = fold(prog, &scratch, prog->defs[d].body);
	cal_state_release(&scratch);
	/* folding drops branches: bad must not point into freed nodes, and
	   an error only a dropped branch reached is no longer reachable */
	rc = analyse(prog);
	if (rc < 0)
		return err_set(err, rc, "out of memory");
	for (d = 0; d < prog->ndefs; d++) {
		prog->defs[d].height = cal_node_height(prog->defs[d].body);
		prog->defs[d].size = cal_node_count(prog->defs[d].body);
	}
	return ERR_OK;
}
