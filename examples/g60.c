/*
 * g60.c -- the 60 degree gloss of a material, read as glossmeter reads it.
 *
 * usage: g60 [model [specularity [roughness]]]    (ward-gmd 0.05 0.03)
 *
 * Prints "G60 value error evaluations"; the value is the one
 * `glossmeter -m model -s specularity -r roughness -i d523-60` prints.
 * Build against an installed gonio:
 *
 *     cc -o g60 g60.c $(pkg-config --cflags --libs gonio)
 */
#include <stdio.h>
#include <stdlib.h>

#include <gonio/brdf.h>
#include <gonio/meter.h>

/* A number from the command line, all of it, or exit. */
static double
number(const char *text)
{
	char *end;
	double v = strtod(text, &end);

	if (end == text || *end != '\0') {
		fprintf(stderr, "g60: '%s' is not a number\n", text);
		exit(1);
	}
	return v;
}

int
main(int argc, char **argv)
{
	const char *name = argc > 1 ? argv[1] : "ward-gmd";
	const brdf_model *model = brdf_find(name);
	const meter_instrument *g60 = meter_instrument_find("d523-60");
	brdf_inst material;
	meter_opts opts;
	meter_work work;
	meter_reading r;
	err_rec e;
	int rc;

	if (model == NULL || g60 == NULL) {
		fprintf(stderr, "g60: unknown model '%s'\n", name);
		return 1;
	}
	err_clear(&e);
	/* the model's defaults (grey 0.5, plastic), then the arguments */
	brdf_inst_init(&material, model);
	material.spec = argc > 2 ? number(argv[2]) : 0.05;
	if (model->roughness >= 0)
		brdf_inst_set(&material, model->roughness,
			argc > 3 ? number(argv[3]) : 0.03);
	if (brdf_inst_finish(&material, &e) != ERR_OK) {
		err_print(stderr, "g60", &e);
		return 1;
	}

	meter_opts_init(&opts);         /* glossmeter's default tolerances */
	meter_work_init(&work);
	rc = meter_read(g60, NULL, &material, &opts, &work, &r, &e);
	meter_work_free(&work);
	if (rc != ERR_OK) {
		err_print(stderr, "g60", &e);
		return err_exit_status(rc);
	}
	if (r.status != METER_CONVERGED) {
		fprintf(stderr, "g60: %s\n", r.note);
		return 1;
	}
	printf("%s\t%.6f\t%.3g\t%ld\n", g60->column, r.value, r.err, r.evals);
	return 0;
}
