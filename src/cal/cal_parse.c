/*
 * cal_parse.c -- lexer and recursive-descent parser.
 *
 *     file  := { ';' | defn }
 *     defn  := NAME [ '(' NAME { ',' NAME } ')' ] ( '=' | ':' ) E1 ( ';' | EOF )
 *     E1    := E2 { ( '+' | '-' ) E2 }
 *     E2    := E3 { ( '*' | '/' ) E3 }
 *     E3    := E4 [ '^' E3 ]                   right-associative
 *     E4    := ( '-' | '+' ) E4 | E5           so -2^2 = (-2)^2
 *     E5    := NUMBER | NAME [ '(' E1 { ',' E1 } ')' ] | '(' E1 ')'
 *
 * Names may carry Radiance's context mark '`' ("un2`P.", "interp_arr`").
 * A program is one context, the global one, so a name is read the way
 * Radiance qualifies it there: a leading mark (explicit local) and a
 * trailing one (explicit global) are dropped, marks inside are part of the
 * name.  A parameter called with arguments ("v1(1)" in dot(v1, v2)) takes
 * a function: see cal_link.c.
 *
 * Every recursion is counted against max_depth and every tree's height is
 * bounded by it too, so neither parsing nor the recursive passes over the
 * tree can exhaust the C stack, whatever the input.
 */
#include "cal_int.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { TK_EOF = 256, TK_NUM, TK_NAME };

typedef struct parser {
	cal_prog *prog;
	int file;
	const char *p, *end;
	int line;
	err_rec *err;
	int depth;
	/* current token */
	int tok;
	int tokline;
	double num;
	const char *name;
	size_t namelen;
	int marked;            /* the name token had a context mark */
	int channel;           /* the name token was an input channel "$n" */
	/* parameters of the function being parsed */
	const int *params;
	int nparams;
	/* an expression against a linked program: no new names, own count */
	int readonly;
	long nodes;
} parser;

static int
is_letter(int c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

static int
is_digit(int c)
{
	return c >= '0' && c <= '9';
}

/* Radiance's context mark */
#define CONTEXT_MARK '`'

static int
is_name_char(int c)
{
	return is_letter(c) || is_digit(c) || c == '_' || c == '.' ||
		c == CONTEXT_MARK;
}

static const char *
file_name(const parser *ps)
{
	return cal_file_name(ps->prog, ps->file);
}

static int syntax(parser *ps, int line, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

static int
syntax(parser *ps, int line, const char *fmt, ...)
{
	char msg[400];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	return err_set_at(ps->err, ERR_INPUT, file_name(ps), line, "%s", msg);
}

/* How the current token reads in a message. */
static void
describe_token(const parser *ps, char *buf, size_t size)
{
	switch (ps->tok) {
	case TK_EOF:
		snprintf(buf, size, "end of input");
		break;
	case TK_NUM:
		snprintf(buf, size, "a number");
		break;
	case TK_NAME:
		snprintf(buf, size, "'%.*s'", (int)(ps->namelen > 60 ? 60 : ps->namelen),
			ps->name);
		break;
	default:
		snprintf(buf, size, "'%c'", ps->tok);
		break;
	}
}

static int
expected(parser *ps, const char *what)
{
	char found[80];

	describe_token(ps, found, sizeof found);
	return err_set_at(ps->err, ERR_INPUT, file_name(ps), ps->tokline,
		"expected %s, found %s", what, found);
}

static int
skip_space(parser *ps)
{
	while (ps->p < ps->end) {
		int c = (unsigned char)*ps->p;

		if (c == '\n') {
			ps->line++;
			ps->p++;
		} else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
			ps->p++;
		} else if (c == '{') {
			int open_line = ps->line;
			long level = 1;

			ps->p++;
			while (level > 0) {
				if (ps->p == ps->end)
					return err_set_at(ps->err, ERR_INPUT,
						file_name(ps), open_line,
						"unterminated comment");
				c = (unsigned char)*ps->p++;
				if (c == '{')
					level++;
				else if (c == '}')
					level--;
				else if (c == '\n')
					ps->line++;
			}
		} else if (c == '}') {
			return err_set_at(ps->err, ERR_INPUT, file_name(ps), ps->line,
				"'}' without a '{' to close");
		} else {
			break;
		}
	}
	return ERR_OK;
}

static int
lex_number(parser *ps)
{
	const char *s = ps->p, *q = s;
	char buf[512];
	int digits = 0;
	size_t len;
	char *end;

	while (q < ps->end && is_digit((unsigned char)*q))
		q++, digits++;
	if (q < ps->end && *q == '.') {
		q++;
		while (q < ps->end && is_digit((unsigned char)*q))
			q++, digits++;
	}
	if (digits > 0 && q < ps->end && (*q == 'e' || *q == 'E')) {
		const char *e = q + 1;

		if (e < ps->end && (*e == '+' || *e == '-'))
			e++;
		if (e < ps->end && is_digit((unsigned char)*e)) {
			while (e < ps->end && is_digit((unsigned char)*e))
				e++;
			q = e;
		} else {
			q = e;   /* "1e", "1e+": reported below */
			digits = -1;
		}
	}
	/* a number runs into a name ("2x", "1e", "1.5.2"): one bad token */
	if (digits <= 0 || (q < ps->end && is_name_char((unsigned char)*q))) {
		while (q < ps->end && is_name_char((unsigned char)*q))
			q++;
		len = (size_t)(q - s);
		return syntax(ps, ps->line, "bad number '%.*s%s'",
			(int)(len > 40 ? 40 : len), s, len > 40 ? "..." : "");
	}
	len = (size_t)(q - s);
	if (len >= sizeof buf)
		return syntax(ps, ps->line, "number longer than %d characters",
			(int)sizeof buf - 1);
	memcpy(buf, s, len);
	buf[len] = '\0';
	ps->num = strtod(buf, &end);
	if (*end != '\0' || !(ps->num <= 1.79769313486231570e308))
		return syntax(ps, ps->line, "number out of range '%.40s'", buf);
	ps->p = q;
	ps->tok = TK_NUM;
	return ERR_OK;
}

/*
 * Radiance's renderers read input channel $n as ray variable n: $1..$12
 * are Dx Dy Dz Nx Ny Nz Px Py Pz T Rdot S.  Any other channel stays the
 * name "$n", an undefined variable if it is ever evaluated.
 */
static int
lex_channel(parser *ps)
{
	static const char *const ray[] = { "Dx", "Dy", "Dz", "Nx", "Ny", "Nz",
		"Px", "Py", "Pz", "T", "Rdot", "S" };
	const char *q = ps->p + 1;
	long n = 0;

	while (q < ps->end && is_digit((unsigned char)*q)) {
		if (n < 1000)
			n = 10 * n + (*q - '0');
		q++;
	}
	if (n >= 1 && n <= 12) {
		ps->name = ray[n - 1];
		ps->namelen = strlen(ps->name);
	} else {
		ps->name = ps->p;
		ps->namelen = (size_t)(q - ps->p);
	}
	ps->p = q;
	ps->tok = TK_NAME;
	ps->channel = 1;
	ps->marked = 0;
	return ERR_OK;
}

static int
lex(parser *ps)
{
	int rc = skip_space(ps), c;

	if (rc < 0)
		return rc;
	ps->tokline = ps->line;
	if (ps->p == ps->end) {
		ps->tok = TK_EOF;
		return ERR_OK;
	}
	c = (unsigned char)*ps->p;
	if (is_digit(c) || (c == '.' && ps->p + 1 < ps->end &&
	    is_digit((unsigned char)ps->p[1])))
		return lex_number(ps);
	ps->channel = 0;
	if (is_letter(c) || c == CONTEXT_MARK) {
		const char *q = ps->p, *start = ps->p;

		while (q < ps->end && is_name_char((unsigned char)*q))
			q++;
		ps->name = ps->p;
		ps->namelen = (size_t)(q - ps->p);
		ps->marked = memchr(start, CONTEXT_MARK, ps->namelen) != NULL;
		ps->p = q;
		/* the global context: drop an outer mark at either end */
		if (ps->namelen > 0 && ps->name[0] == CONTEXT_MARK) {
			ps->name++;
			ps->namelen--;
		}
		if (ps->namelen > 0 && ps->name[ps->namelen - 1] == CONTEXT_MARK)
			ps->namelen--;
		if (ps->namelen == 0 || !is_letter((unsigned char)ps->name[0]))
			return syntax(ps, ps->line, "bad name '%.*s'",
				(int)(q - start > 40 ? 40 : q - start), start);
		if (ps->namelen > (size_t)ps->prog->lim.max_name) {
			char buf[64];

			snprintf(buf, sizeof buf, "%.40s...", ps->name);
			return err_set_at(ps->err, ERR_LIMIT, file_name(ps), ps->line,
				"name longer than %d characters '%s'",
				ps->prog->lim.max_name, buf);
		}
		ps->tok = TK_NAME;
		return ERR_OK;
	}
	if (c == '$' && ps->p + 1 < ps->end && is_digit((unsigned char)ps->p[1]))
		return lex_channel(ps);
	if (c != '\0' && strchr("()+-*/^,;=:", c) != NULL) {
		ps->p++;
		ps->tok = c;
		return ERR_OK;
	}
	if (c >= 0x21 && c < 0x7f) {
		char s[2] = { (char)c, '\0' };

		return syntax(ps, ps->line, "unexpected character '%s'", s);
	} else {
		char s[8];

		snprintf(s, sizeof s, "\\x%02x", c);
		return syntax(ps, ps->line, "unexpected byte '%s' (not a text file?)", s);
	}
}

cal_node *
cal_node_new(long *count, long max, int op, int nkid)
{
	cal_node *n;

	if (*count >= max)
		return NULL;
	n = calloc(1, sizeof *n + (size_t)nkid * sizeof n->kid[0]);
	if (n == NULL)
		return NULL;
	++*count;
	n->op = (unsigned char)op;
	n->nkid = nkid;
	n->height = 1;
	return n;
}

static cal_node *
new_node(parser *ps, int op, int nkid, int *rc)
{
	long *count = ps->readonly ? &ps->nodes : &ps->prog->nnodes;
	cal_node *n = cal_node_new(count, ps->prog->lim.max_nodes, op, nkid);

	if (n == NULL) {
		if (*count >= ps->prog->lim.max_nodes)
			*rc = err_set_at(ps->err, ERR_LIMIT, file_name(ps), ps->tokline,
				"program larger than %ld expression nodes",
				ps->prog->lim.max_nodes);
		else
			*rc = err_set(ps->err, ERR_NOMEM, "out of memory");
		return NULL;
	}
	n->file = ps->file;
	n->line = ps->tokline;
	return n;
}

static void
free_tree(parser *ps, cal_node *n)
{
	cal_node_free(ps->readonly ? NULL : ps->prog, n);
}

/* Symbol of the current name token; unknown names fail in readonly mode. */
static int
name_sym(parser *ps, const char *name, size_t len, int line, int called)
{
	int s;

	if (!ps->readonly)
		return cal_sym_intern(ps->prog, name, len, ps->err);
	s = cal_sym_find(ps->prog, name, len);
	if (s < 0)
		return err_set_at(ps->err, ERR_INPUT, file_name(ps), line,
			"undefined %s '%.*s'", called ? "function" : "variable",
			(int)(len > 60 ? 60 : len), name);
	return s;
}

static int
too_deep(parser *ps)
{
	return err_set_at(ps->err, ERR_LIMIT, file_name(ps), ps->tokline,
		"expression nested too deeply (more than %d levels)",
		ps->prog->lim.max_depth);
}

/* Set a parent's height from its kids; fail past the nesting limit. */
static int
set_height(parser *ps, cal_node *n)
{
	int i, h = 0;

	for (i = 0; i < n->nkid; i++)
		if (n->kid[i]->height > h)
			h = n->kid[i]->height;
	if (h + 1 > ps->prog->lim.max_depth)
		return too_deep(ps);
	n->height = (unsigned short)(h + 1);
	return ERR_OK;
}

static int parse_e1(parser *ps, cal_node **out);

static int
binary(parser *ps, int op, cal_node *a, cal_node *b, cal_node **out)
{
	int rc = ERR_OK;
	cal_node *n = new_node(ps, op, 2, &rc);

	if (n == NULL) {
		free_tree(ps, a);
		free_tree(ps, b);
		return rc;
	}
	n->kid[0] = a;
	n->kid[1] = b;
	rc = set_height(ps, n);
	if (rc < 0) {
		free_tree(ps, n);
		return rc;
	}
	*out = n;
	return ERR_OK;
}

/*
 * Arguments of a call whose name token has been consumed; '(' is current.
 * op is CAL_OP_NAME (index a symbol) or CAL_OP_PCALL (index a parameter).
 */
static int
parse_call(parser *ps, int op, int index, int line, cal_node **out)
{
	cal_node *args[8], **many = args, *n;
	int nargs = 0, cap = 8, rc, i;

	rc = lex(ps);
	for (;;) {
		cal_node *a = NULL;

		if (rc == ERR_OK)
			rc = parse_e1(ps, &a);
		if (rc < 0)
			break;
		if (nargs == cap) {
			cal_node **nm = malloc((size_t)cap * 2 * sizeof *nm);

			if (nm == NULL) {
				free_tree(ps, a);
				rc = err_set(ps->err, ERR_NOMEM, "out of memory");
				break;
			}
			memcpy(nm, many, (size_t)nargs * sizeof *nm);
			if (many != args)
				free(many);
			many = nm;
			cap *= 2;
		}
		many[nargs++] = a;
		if (ps->tok == ',') {
			rc = lex(ps);
			continue;
		}
		if (ps->tok != ')')
			rc = expected(ps, "')' after function arguments");
		else
			rc = lex(ps);
		break;
	}
	n = NULL;
	if (rc == ERR_OK && (n = new_node(ps, op, nargs, &rc)) != NULL) {
		n->index = index;
		n->aux = op == CAL_OP_NAME;
		n->line = line;
		for (i = 0; i < nargs; i++)
			n->kid[i] = many[i];
		nargs = 0;
		rc = set_height(ps, n);
		if (rc < 0) {
			free_tree(ps, n);
			n = NULL;
		}
	}
	for (i = 0; i < nargs; i++)
		free_tree(ps, many[i]);
	if (many != args)
		free(many);
	if (rc < 0)
		return rc;
	*out = n;
	return ERR_OK;
}

static int
parse_e5(parser *ps, cal_node **out)
{
	int rc = ERR_OK;

	if (ps->tok == TK_NUM) {
		cal_node *n = new_node(ps, CAL_OP_CONST, 0, &rc);

		if (n == NULL)
			return rc;
		n->value = ps->num;
		rc = lex(ps);
		if (rc < 0) {
			free_tree(ps, n);
			return rc;
		}
		*out = n;
		return ERR_OK;
	}
	if (ps->tok == TK_NAME) {
		int line = ps->tokline, sym, i;
		const char *name;
		size_t namelen;
		cal_node *n;

		name = ps->name;
		namelen = ps->namelen;
		rc = lex(ps);
		if (rc < 0)
			return rc;
		for (i = 0; i < ps->nparams; i++) {
			const char *pn = ps->prog->syms[ps->params[i]].name;

			if (strncmp(pn, name, namelen) == 0 && pn[namelen] == '\0')
				break;
		}
		if (i < ps->nparams) {
			if (ps->tok == '(')
				return parse_call(ps, CAL_OP_PCALL, i, line, out);
			n = new_node(ps, CAL_OP_PARAM, 0, &rc);
			if (n == NULL)
				return rc;
			n->index = i;
			n->line = line;
			*out = n;
			return ERR_OK;
		}
		sym = name_sym(ps, name, namelen, line, ps->tok == '(');
		if (sym < 0)
			return sym;
		if (ps->tok == '(')
			return parse_call(ps, CAL_OP_NAME, sym, line, out);
		n = new_node(ps, CAL_OP_NAME, 0, &rc);
		if (n == NULL)
			return rc;
		n->index = sym;
		n->line = line;
		*out = n;
		return ERR_OK;
	}
	if (ps->tok == '(') {
		int line = ps->tokline;
		cal_node *n = NULL;

		rc = lex(ps);
		if (rc == ERR_OK)
			rc = parse_e1(ps, &n);
		if (rc < 0)
			return rc;
		if (ps->tok != ')') {
			char what[64];

			free_tree(ps, n);
			snprintf(what, sizeof what, "')' to match '(' on line %d", line);
			return expected(ps, what);
		}
		rc = lex(ps);
		if (rc < 0) {
			free_tree(ps, n);
			return rc;
		}
		*out = n;
		return ERR_OK;
	}
	if (ps->tok == ')')
		return syntax(ps, ps->tokline, "unbalanced parentheses: "
			"expected an expression before ')'");
	return expected(ps, "an expression");
}

static int
parse_e4(parser *ps, cal_node **out)
{
	int rc;

	if (ps->tok == '-' || ps->tok == '+') {
		int neg = ps->tok == '-';
		cal_node *a = NULL, *n;

		if (++ps->depth > ps->prog->lim.max_depth)
			return too_deep(ps);
		rc = lex(ps);
		if (rc == ERR_OK)
			rc = parse_e4(ps, &a);
		ps->depth--;
		if (rc < 0)
			return rc;
		if (!neg) {
			*out = a;
			return ERR_OK;
		}
		if (a->op == CAL_OP_CONST) {
			a->value = -a->value;
			*out = a;
			return ERR_OK;
		}
		n = new_node(ps, CAL_OP_NEG, 1, &rc);
		if (n == NULL) {
			free_tree(ps, a);
			return rc;
		}
		n->kid[0] = a;
		rc = set_height(ps, n);
		if (rc < 0) {
			free_tree(ps, n);
			return rc;
		}
		*out = n;
		return ERR_OK;
	}
	return parse_e5(ps, out);
}

static int
parse_e3(parser *ps, cal_node **out)
{
	cal_node *a = NULL, *b = NULL;
	int rc = parse_e4(ps, &a);

	if (rc < 0)
		return rc;
	if (ps->tok != '^') {
		*out = a;
		return ERR_OK;
	}
	if (++ps->depth > ps->prog->lim.max_depth) {
		free_tree(ps, a);
		return too_deep(ps);
	}
	rc = lex(ps);
	if (rc == ERR_OK)
		rc = parse_e3(ps, &b);
	ps->depth--;
	if (rc < 0) {
		free_tree(ps, a);
		return rc;
	}
	return binary(ps, CAL_OP_POW, a, b, out);
}

static int
parse_e2(parser *ps, cal_node **out)
{
	cal_node *a = NULL;
	int rc = parse_e3(ps, &a);

	while (rc == ERR_OK && (ps->tok == '*' || ps->tok == '/')) {
		int op = ps->tok == '*' ? CAL_OP_MUL : CAL_OP_DIV;
		cal_node *b = NULL;

		rc = lex(ps);
		if (rc == ERR_OK)
			rc = parse_e3(ps, &b);
		if (rc < 0) {
			free_tree(ps, a);
			return rc;
		}
		rc = binary(ps, op, a, b, &a);
		if (rc < 0)
			return rc;
	}
	if (rc < 0)
		return rc;
	*out = a;
	return ERR_OK;
}

static int
parse_e1(parser *ps, cal_node **out)
{
	cal_node *a = NULL;
	int rc;

	if (++ps->depth > ps->prog->lim.max_depth) {
		ps->depth--;
		return too_deep(ps);
	}
	rc = parse_e2(ps, &a);
	while (rc == ERR_OK && (ps->tok == '+' || ps->tok == '-')) {
		int op = ps->tok == '+' ? CAL_OP_ADD : CAL_OP_SUB;
		cal_node *b = NULL;

		rc = lex(ps);
		if (rc == ERR_OK)
			rc = parse_e2(ps, &b);
		if (rc < 0) {
			free_tree(ps, a);
			break;
		}
		rc = binary(ps, op, a, b, &a);
	}
	ps->depth--;
	if (rc < 0)
		return rc;
	*out = a;
	return ERR_OK;
}

static void
parser_init(parser *ps, cal_prog *prog, int file, const char *text, size_t len,
	err_rec *err)
{
	memset(ps, 0, sizeof *ps);
	ps->prog = prog;
	ps->file = file;
	ps->p = text;
	ps->end = text + len;
	ps->line = 1;
	ps->err = err;
}

/* One definition; the current token is its name. */
static int
parse_def(parser *ps, cal_parsed_def *d)
{
	int params[256], np = 0, rc, sym, i;
	const char *dname;

	memset(d, 0, sizeof *d);
	d->line = ps->tokline;
	sym = cal_sym_intern(ps->prog, ps->name, ps->namelen, ps->err);
	if (sym < 0)
		return sym;
	dname = ps->prog->syms[sym].name;
	rc = lex(ps);
	if (rc < 0)
		return rc;
	if (ps->tok == '(') {
		d->is_func = 1;
		do {
			rc = lex(ps);
			if (rc < 0)
				return rc;
			if (ps->tok != TK_NAME || ps->marked || ps->channel) {
				char what[320];

				snprintf(what, sizeof what,
					"a parameter name in the definition of '%s'", dname);
				return expected(ps, what);
			}
			if (np == (int)(sizeof params / sizeof params[0]))
				return err_set_at(ps->err, ERR_LIMIT, file_name(ps),
					ps->tokline, "more than %d parameters in '%s'",
					np, dname);
			params[np] = cal_sym_intern(ps->prog, ps->name, ps->namelen,
				ps->err);
			if (params[np] < 0)
				return params[np];
			for (i = 0; i < np; i++)
				if (params[i] == params[np])
					return err_set_at(ps->err, ERR_INPUT,
						file_name(ps), ps->tokline,
						"parameter '%s' appears twice in '%s'",
						ps->prog->syms[params[np]].name, dname);
			np++;
			rc = lex(ps);
			if (rc < 0)
				return rc;
		} while (ps->tok == ',');
		if (ps->tok != ')')
			return expected(ps, "',' or ')' after a parameter name");
		rc = lex(ps);
		if (rc < 0)
			return rc;
	}
	if (ps->tok != '=' && ps->tok != ':') {
		char what[320];

		snprintf(what, sizeof what, "'=' or ':' after '%s'", dname);
		return expected(ps, what);
	}
	d->is_const = ps->tok == ':';
	d->sym = sym;
	d->nparams = np;
	ps->params = params;
	ps->nparams = np;
	rc = lex(ps);
	if (rc == ERR_OK)
		rc = parse_e1(ps, &d->body);
	ps->params = NULL;
	ps->nparams = 0;
	if (rc < 0)
		return rc;
	if (ps->tok == TK_EOF)          /* the last one needs no ';' */
		return ERR_OK;
	if (ps->tok != ';') {
		char what[320];

		free_tree(ps, d->body);
		d->body = NULL;
		snprintf(what, sizeof what, "';' after the definition of '%s'", dname);
		return expected(ps, what);
	}
	return lex(ps);
}

int
cal_parse_defs(cal_prog *prog, int file, const char *text, size_t len,
	cal_parsed_def **defs, int *ndefs, err_rec *err)
{
	parser ps;
	cal_parsed_def *list = NULL;
	int n = 0, cap = 0, rc;

	parser_init(&ps, prog, file, text, len, err);
	rc = lex(&ps);
	while (rc == ERR_OK && ps.tok != TK_EOF) {
		if (ps.tok == ';') {
			rc = lex(&ps);
			continue;
		}
		if (ps.tok != TK_NAME) {
			rc = expected(&ps, "a definition");
			break;
		}
		if (ps.channel) {
			rc = syntax(&ps, ps.tokline, "an output channel ('$' "
				"assignment) is for rcalc, not a function file");
			break;
		}
		if (n == cap) {
			int ncap = cap ? 2 * cap : 32;
			cal_parsed_def *nl = realloc(list, (size_t)ncap * sizeof *nl);

			if (nl == NULL) {
				rc = err_set(err, ERR_NOMEM, "out of memory");
				break;
			}
			list = nl;
			cap = ncap;
		}
		rc = parse_def(&ps, &list[n]);
		if (list[n].body != NULL)
			n++;
	}
	*defs = list;
	*ndefs = n;
	return rc;
}

int
cal_parse_expr(const cal_prog *prog, const char *text, size_t len,
	cal_node **out, err_rec *err)
{
	parser ps;
	cal_node *n = NULL;
	int rc;

	/* readonly: the program is only read, never written */
	parser_init(&ps, (cal_prog *)prog, -1, text, len, err);
	ps.readonly = 1;
	rc = lex(&ps);
	if (rc == ERR_OK)
		rc = parse_e1(&ps, &n);
	if (rc == ERR_OK && ps.tok == ';')
		rc = lex(&ps);
	if (rc == ERR_OK && ps.tok != TK_EOF)
		rc = expected(&ps, "end of expression");
	if (rc < 0) {
		cal_node_free(NULL, n);
		return rc;
	}
	*out = n;
	return ERR_OK;
}
