/*
 * fitg20.c -- the roughness that gives a material a 20 degree gloss,
 * solved as glossfit solves it.
 *
 * usage: fitg20 [gloss [model [specularity]]]     (80 ward-gmd 0.05)
 *
 * Prints "parameter value uncertainty G20 reading"; value and reading are
 * the ones `glossfit -m model -s specularity -t d523-20 gloss` prints.
 * Build against an installed gonio:
 *
 *     cc -o fitg20 fitg20.c $(pkg-config --cflags --libs gonio)
 */
#include <stdio.h>
#include <stdlib.h>

#include <gonio/gonio.h>

static double
number(const char *text)
{
	char *end;
	double v = strtod(text, &end);

	if (end == text || *end != '\0') {
		fprintf(stderr, "fitg20: '%s' is not a number\n", text);
		exit(1);
	}
	return v;
}

int
main(int argc, char **argv)
{
	const char *name = argc > 2 ? argv[2] : "ward-gmd";
	const brdf_model *model = brdf_find(name);
	fit_target target;
	fit_opts opts;
	fit_result res;
	brdf_inst start;
	err_rec e;
	int which;

	if (model == NULL) {
		fprintf(stderr, "fitg20: unknown model '%s'\n", name);
		return 1;
	}
	err_clear(&e);
	target.ins = meter_instrument_find("d523-20");
	target.value = argc > 1 ? number(argv[1]) : 80;
	brdf_inst_init(&start, model);
	start.spec = argc > 3 ? number(argv[3]) : 0.05;
	fit_opts_init(&opts);           /* tolerance 0.01 GU */
	/* the free quantity: the model's roughness parameter */
	if (fit_quantity_find(model, "rough", &which, &e) != ERR_OK ||
	    brdf_inst_finish(&start, &e) != ERR_OK ||
	    fit_solve(&start, &target, 1, &which, &opts, &res, &e) != ERR_OK) {
		err_print(stderr, "fitg20", &e);
		return err_exit_status(e.code);
	}
	printf("%s\t%.9g\t%.3g\t%s\t%.6f\n", fit_quantity_name(model, which),
		res.value[0], res.uncert[0], target.ins->column,
		res.reading[0].value);
	return 0;
}
