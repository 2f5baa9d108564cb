/*
 * pcompare -- compare two pictures (Radiance HDR, OpenEXR, PNG) pixel by
 * pixel: RMSE and largest difference relative to the reference's mean
 * luminance, with optional tolerances for regression tests.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "base/parse.h"
#include "image/img.h"
#include "tool.h"

static const char *const prog = "pcompare";

int
main(int argc, char **argv)
{
	double tol_rmse = HUGE_VAL, tol_max = HUGE_VAL;
	enum img_lum_weights w = IMG_LUM_RADIANCE;
	img_image test = { 0, 0, NULL }, ref = { 0, 0, NULL };
	img_diff d;
	err_rec e;
	int quiet = 0, rc, beyond;
	const char *const weights[] = { "radiance", "rec709", NULL };
	const int weight_values[] = { IMG_LUM_RADIANCE, IMG_LUM_REC709 };
	const char *pic, *refpic;
	int wi = IMG_LUM_RADIANCE, nops;
	char **ops;
	tool_opt opts[] = {
		{ .name = "-rmse", .kind = TOOL_REAL, .nval = 1, .lo = 0, .hi = 1e30,
		  .dest = &tol_rmse, .metavar = "rel_rmse", .help = "Tolerance of "
		  "the RMS difference relative to the reference's mean "
		  "luminance." },
		{ .name = "-max", .kind = TOOL_REAL, .nval = 1, .lo = 0, .hi = 1e30,
		  .dest = &tol_max, .metavar = "rel_max", .help = "Tolerance of "
		  "the largest difference relative to the mean luminance." },
		{ .name = "-w", .kind = TOOL_CHOICE, .dest = &wi,
		  .choices = weights, .values = weight_values,
		  .metavar = "radiance|rec709", .help = "Luminance weights "
		  "(default radiance)." },
		{ .name = "-q", .kind = TOOL_FLAG, .dest = &quiet,
		  .help = "Print only a comparison beyond tolerance." },
		{ .name = "-t", .kind = TOOL_OLD, .new_name = "-rmse" },
		{ .name = "-m", .kind = TOOL_OLD, .new_name = "-max" },
		{ .name = NULL }
	};
	const tool_cmd cmd = { .prog = prog, .operands = "picture reference",
		.about = "Compare two pictures (Radiance HDR, OpenEXR, PNG) pixel "
		"by pixel; exit 1 beyond a tolerance.", .opts = opts,
		.min_ops = 2, .max_ops = 2 };

	err_clear(&e);
	if ((rc = tool_parse(&cmd, argc, argv, &ops, &nops)) != 0)
		return rc == TOOL_DONE ? tool_close_stdout(prog) : rc;
	w = (enum img_lum_weights)wi;
	pic = ops[0];
	refpic = ops[1];
	free(ops);
	if ((rc = img_read(pic, &test, NULL, &e)) != ERR_OK ||
	    (rc = img_read(refpic, &ref, NULL, &e)) != ERR_OK ||
	    (rc = img_compare(&test, &ref, w, &d, &e)) != ERR_OK) {
		img_free(&test);
		img_free(&ref);
		return tool_fail(prog, &e);
	}
	img_free(&test);
	img_free(&ref);
	beyond = d.rel_rmse > tol_rmse || d.rel_max > tol_max;
	if (!quiet || beyond)
		printf("%s\trel_rmse %.3g\trel_max %.3g at %d %d\trmse %.4g\t"
		    "max %.4g\tmean_lum %.4g%s\n", pic, d.rel_rmse,
		    d.rel_max, d.max_x, d.max_y, d.rmse, d.max_abs, d.mean_lum,
		    beyond ? "\tbeyond tolerance" : "");
	rc = tool_close_stdout(prog);
	return rc != 0 ? rc : beyond;
}
