/*
 * caleval -- gonio's .cal evaluator from the command line, for comparing
 * it with Radiance's rcalc (scripts/calcompat); not installed, not a test.
 *
 *     caleval [-s name=value]... [-f file]... [-e text]... [-l]
 *
 * -s declares an external and sets it (the ray variables are declared
 * with value 0 first); -f and -e load definitions in order.  Then -l lists
 * the definitions of the loaded files ("name function N", "name variable"
 * or "name constant"; functions that take functions are left out), or else
 * every line of standard input is an expression whose value is printed
 * with 17 digits, or "error: message".  Exit 1 when loading fails.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cal/cal_int.h"

enum { MAX_SET = 64 };

static int
fail(const err_rec *e)
{
	fprintf(stderr, "caleval: %s:%ld: %s\n", e->file, e->line, e->msg);
	return 1;
}

static void
list(const cal_prog *p, int first_file)
{
	int d;

	for (d = 0; d < p->ndefs; d++) {
		const cal_def *def = &p->defs[d];

		if (def->file < first_file || def->fparams != 0)
			continue;
		if (def->is_func)
			printf("%s function %d\n", p->syms[def->sym].name, def->nparams);
		else
			printf("%s %s\n", p->syms[def->sym].name,
				def->is_const ? "constant" : "variable");
	}
}

int
main(int argc, char **argv)
{
	const char *set_name[MAX_SET];
	double set_value[MAX_SET];
	int nset = 0, do_list = 0, first_file, i, rc = 0;
	char line[4096];
	err_rec e;
	cal_prog *p;
	cal_state *s;

	err_clear(&e);
	p = cal_prog_new(NULL, &e);
	if (p == NULL || cal_prog_add_ray_vars(p, &e) < 0)
		return fail(&e);
	first_file = p->nfiles;
	for (i = 1; i < argc; i++) {
		const char *a = argv[i];

		if (strcmp(a, "-l") == 0) {
			do_list = 1;
		} else if (strcmp(a, "-s") == 0 && i + 1 < argc && nset < MAX_SET) {
			char *eq = strchr(argv[++i], '=');

			if (eq == NULL) {
				fprintf(stderr, "caleval: -s needs name=value\n");
				return 1;
			}
			*eq = '\0';
			set_name[nset] = argv[i];
			set_value[nset++] = strtod(eq + 1, NULL);
			if (cal_prog_external(p, argv[i], &e) < 0)
				return fail(&e);
		} else if (strcmp(a, "-f") == 0 && i + 1 < argc) {
			if (cal_prog_load_file(p, argv[++i], &e) < 0)
				return fail(&e);
		} else if (strcmp(a, "-e") == 0 && i + 1 < argc) {
			if (cal_prog_load_string(p, "-e", argv[++i], &e) < 0)
				return fail(&e);
		} else {
			fprintf(stderr, "usage: caleval [-s name=value]... "
				"[-f file]... [-e text]... [-l]\n");
			return 1;
		}
	}
	if (cal_prog_link(p, &e) < 0)
		return fail(&e);
	if (do_list) {
		list(p, first_file);
		cal_prog_free(p);
		return 0;
	}
	s = cal_state_new(p, &e);
	if (s == NULL)
		return fail(&e);
	for (i = 0; i < nset; i++)
		cal_state_set(s, cal_prog_external(p, set_name[i], &e), set_value[i]);
	while (fgets(line, sizeof line, stdin) != NULL) {
		double v = 0;

		line[strcspn(line, "\n")] = '\0';
		err_clear(&e);
		if (cal_eval_expr(p, s, line, &v, &e) == ERR_OK)
			printf("%.17g\n", v);
		else
			printf("error: %s\n", e.msg);
	}
	cal_state_free(s);
	cal_prog_free(p);
	return rc;
}
