/*
 * tool_opt.c -- the table-driven option parser and its help.
 */
#include "tool_opt.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"

/* The k-th option of the command (shared ones first), or NULL. */
static const tool_opt *
opt_at(const tool_cmd *c, int k)
{
	int ns = 0;

	if (c->shared != NULL)
		while (c->shared[ns].name != NULL)
			ns++;
	if (k < ns)
		return &c->shared[k];
	if (c->opts == NULL)
		return NULL;
	return c->opts[k - ns].name != NULL ? &c->opts[k - ns] : NULL;
}

static const tool_opt *
find_opt(const tool_cmd *c, const char *name)
{
	const tool_opt *o;
	int k;

	for (k = 0; (o = opt_at(c, k)) != NULL; k++)
		if (strcmp(o->name, name) == 0)
			return o;
	return NULL;
}

/* A word that begins an option rather than being a value: '-' and a
 * letter or a second '-' ("-0.5" and "-" are values). */
static int
looks_like_option(const char *a)
{
	return a[0] == '-' && ((a[1] >= 'a' && a[1] <= 'z') ||
		(a[1] >= 'A' && a[1] <= 'Z') || a[1] == '-');
}

int
tool_usage_error(const tool_cmd *c, const char *fmt, ...)
{
	va_list ap;

	fprintf(stderr, "%s: ", c->prog);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fprintf(stderr, "\n%s: '%s --help' lists the options\n", c->prog,
		c->prog);
	return 1;
}

/* How many words the option reads after its name. */
static int
opt_words(const tool_opt *o)
{
	switch (o->kind) {
	case TOOL_FLAG:
	case TOOL_OLD:
		return 0;
	case TOOL_REAL:
	case TOOL_CALL:
	case TOOL_IGNORED:
		return o->nval;
	default:
		return 1;
	}
}

/* "-d needs 3 numbers, got 2"; "-o needs a file". */
static int
missing(const tool_cmd *c, const tool_opt *o, int got)
{
	int n = opt_words(o);

	if ((o->kind == TOOL_REAL || o->numbers) && n > 1)
		return tool_usage_error(c, "%s needs %d numbers, got %d", o->name,
			n, got);
	if (o->kind == TOOL_REAL || o->kind == TOOL_INT || o->numbers)
		return tool_usage_error(c, "%s needs a number", o->name);
	if (n > 1)
		return tool_usage_error(c, "%s needs %d values (%s), got %d",
			o->name, n, o->metavar ? o->metavar : "", got);
	return tool_usage_error(c, "%s needs a value (%s)", o->name,
		o->metavar ? o->metavar : "a word");
}

static int
choice_words(const tool_opt *o, char *buf, size_t size)
{
	size_t len = 0;
	int k;

	buf[0] = '\0';
	for (k = 0; o->choices[k] != NULL && len < size; k++)
		len += (size_t)snprintf(buf + len, size - len, "%s%s",
			k == 0 ? "" : o->choices[k + 1] == NULL ? " or " : ", ",
			o->choices[k]);
	return k;
}

/* Apply option o to its words arg[1..]; 0 or 1 after a message. */
static int
apply(const tool_cmd *c, const tool_opt *o, char **arg)
{
	err_rec e;
	int k, rc = ERR_OK;

	err_clear(&e);
	switch (o->kind) {
	case TOOL_FLAG:
		*(int *)o->dest = o->ival ? o->ival : 1;
		break;
	case TOOL_REAL:
		for (k = 0; k < o->nval && rc == ERR_OK; k++)
			rc = parse_real(arg[1 + k], o->name, o->lo, o->hi,
				(double *)o->dest + k, &e);
		break;
	case TOOL_INT: {
		long v;

		rc = parse_long(arg[1], o->name, (long)o->lo, (long)o->hi, &v, &e);
		if (rc == ERR_OK)
			*(int *)o->dest = (int)v;
		break;
	}
	case TOOL_STRING:
		*(const char **)o->dest = arg[1];
		break;
	case TOOL_STRINGS:
		if (*o->seen == o->max)
			return tool_usage_error(c, "more than %d %s options", o->max,
				o->name);
		((const char **)o->dest)[(*o->seen)++] = arg[1];
		return 0;
	case TOOL_CHOICE:
		for (k = 0; o->choices[k] != NULL; k++)
			if (strcmp(o->choices[k], arg[1]) == 0)
				break;
		if (o->choices[k] == NULL) {
			char known[256];

			choice_words(o, known, sizeof known);
			return tool_usage_error(c, "%s: unknown value '%s' (%s)",
				o->name, arg[1], known);
		}
		*(int *)o->dest = o->values ? o->values[k] : k;
		break;
	case TOOL_CALL:
		rc = o->fn(o, arg, &e);
		break;
	case TOOL_OLD:
		break;
	case TOOL_IGNORED:
		fprintf(stderr, "%s: %s", c->prog, o->name);
		for (k = 0; k < o->nval; k++)
			fprintf(stderr, " %s", arg[1 + k]);
		fprintf(stderr, " ignored: %s\n", o->help);
		break;
	}
	if (rc != ERR_OK) {
		err_print(stderr, c->prog, &e);
		return err_exit_status(rc);
	}
	if (o->seen != NULL)
		*o->seen = 1;
	return 0;
}

int
tool_parse(const tool_cmd *c, int argc, char **argv, char ***ops, int *nops)
{
	char **list;
	int i, n = 0, k, rc, options_end = 0;

	*ops = NULL;
	*nops = 0;
	if (argc >= 2 && (strcmp(argv[1], "-h") == 0 ||
	    strcmp(argv[1], "--help") == 0)) {
		tool_help(c);
		return TOOL_DONE;
	}
	list = malloc(((size_t)argc + 1) * sizeof *list);
	if (list == NULL) {
		fprintf(stderr, "%s: out of memory\n", c->prog);
		return 2;
	}
	for (i = 1; i < argc && i <= c->lead; i++)
		list[n++] = argv[i];
	for (; i < argc; i++) {
		const char *a = argv[i];
		const tool_opt *o;
		int want, got;

		if (options_end || a[0] != '-' || a[1] == '\0') {
			list[n++] = argv[i];
			continue;
		}
		if (strcmp(a, "--") == 0) {
			options_end = 1;
			continue;
		}
		if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
			free(list);
			tool_help(c);
			return TOOL_DONE;
		}
		if ((o = find_opt(c, a)) == NULL) {
			free(list);
			return tool_usage_error(c, "unknown option %s", a);
		}
		if (o->kind == TOOL_OLD) {
			fprintf(stderr, "%s: %s is an old name: use %s\n", c->prog, a,
				o->new_name);
			if ((o = find_opt(c, o->new_name)) == NULL) {
				free(list);
				return tool_usage_error(c, "unknown option %s", a);
			}
		}
		want = opt_words(o);
		/* numbers stop at the next option, so "-d 1 2 -s 3" says
		 * "got 2"; other values are taken as they are */
		for (got = 0; got < want && i + 1 + got < argc; got++)
			if ((o->kind == TOOL_REAL || o->kind == TOOL_INT ||
			    o->numbers) &&
			    looks_like_option(argv[i + 1 + got]))
				break;
		if (got < want) {
			free(list);
			return missing(c, o, got);
		}
		if ((rc = apply(c, o, argv + i)) != 0) {
			free(list);
			return rc;
		}
		i += want;
	}
	k = c->max_ops < 0 ? n : c->max_ops;
	if (n > k) {
		/* name the first operand that has no place */
		rc = k == 0 ? tool_usage_error(c, "unexpected operand '%s' (%s "
			"takes none)", list[k], c->prog) : tool_usage_error(c,
			"unexpected operand '%s' (%s), got %d", list[k],
			c->operands, n);
		free(list);
		return rc;
	}
	if (n < c->min_ops) {
		free(list);
		if (c->min_ops == k)
			return tool_usage_error(c, "%d operand%s expected (%s), got %d",
				k, k == 1 ? "" : "s", c->operands, n);
		return tool_usage_error(c, "too few operands (%s), got %d",
			c->operands, n);
	}
	list[n] = NULL;
	*ops = list;
	*nops = n;
	return 0;
}

/* Print text from column indent, wrapped at 79, the first line starting
 * at column at. */
static void
wrap(const char *text, int at, int indent)
{
	const char *p = text;
	int col = at;

	while (*p) {
		const char *w = p;
		int len;

		while (*p && *p != ' ')
			p++;
		len = (int)(p - w);
		if (col > indent && col + 1 + len > 79) {
			printf("\n%*s", indent, "");
			col = indent;
		} else if (col > indent) {
			putchar(' ');
			col++;
		}
		printf("%.*s", len, w);
		col += len;
		while (*p == ' ')
			p++;
	}
	putchar('\n');
}

void
tool_help(const tool_cmd *c)
{
	const tool_opt *o;
	int nold = 0, nignored = 0, i;

	printf("usage: %s [options]%s%s\n", c->prog, c->operands[0] ? " " : "",
		c->operands);
	wrap(c->about, 0, 0);
	printf("\n");
	for (i = 0; (o = opt_at(c, i)) != NULL; i++) {
		char head[64], known[256];
		const char *mv = o->metavar;
		int len;

		if (o->kind == TOOL_OLD || o->kind == TOOL_IGNORED) {
			nold += o->kind == TOOL_OLD;
			nignored += o->kind == TOOL_IGNORED;
			continue;
		}
		if (o->kind == TOOL_CHOICE && mv == NULL) {
			choice_words(o, known, sizeof known);
			mv = known;
		}
		len = snprintf(head, sizeof head, "  %s%s%s", o->name,
			mv != NULL ? " " : "", mv != NULL ? mv : "");
		if (len > 21) {
			printf("%s\n%22s", head, "");
		} else {
			printf("%-22s", head);
		}
		wrap(o->help, 22, 22);
	}
	printf("  %-20s%s\n", "-h, --help", "This list.");
	if (nold > 0) {
		int k = 0;

		printf("\nOld names, still read for one release:");
		for (i = 0; (o = opt_at(c, i)) != NULL; i++)
			if (o->kind == TOOL_OLD)
				printf("%s %s for %s", k++ ? "," : "", o->name,
					o->new_name);
		printf(".\n");
	}
	if (nignored > 0) {
		printf("\nRead and ignored, with a note on the standard error:\n");
		for (i = 0; (o = opt_at(c, i)) != NULL; i++)
			if (o->kind == TOOL_IGNORED) {
				char head[64];

				snprintf(head, sizeof head, "  %s%s%s", o->name,
					o->metavar != NULL ? " " : "",
					o->metavar != NULL ? o->metavar : "");
				printf("%-22s", head);
				wrap(o->help, 22, 22);
			}
	}
	if (c->more != NULL) {
		printf("\n");
		wrap(c->more, 0, 0);
	}
}
