/*
 * fuzz_cal.c -- the .cal parser, linker and evaluator.
 *
 * The input is a .cal file.  When it links, every variable and every
 * function of up to 8 parameters named in it is evaluated once, with the
 * ray variables at 0 and four real arguments set.  A successful evaluation
 * must give a finite value (anything else is a compute error).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cal/cal.h"
#include "fuzz.h"

enum { FUZZ_CAL_NAMES = 32, FUZZ_CAL_MAX_PARAMS = 8 };

static int name_start(int c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

static int name_char(int c)
{
	return name_start(c) || (c >= '0' && c <= '9') || c == '.';
}

static void eval_name(cal_prog *prog, cal_state *st, const char *name)
{
	static const double args[FUZZ_CAL_MAX_PARAMS] =
		{ 0.5, -1, 2, 0, 3.25, 1e-3, -7, 100 };
	err_rec e;
	int nparams = 0, h, rc;
	double v = 0;
	err_clear(&e);
	switch (cal_prog_lookup(prog, name, &nparams)) {
	case CAL_VARIABLE:
	case CAL_CONSTANT:
		h = cal_prog_variable(prog, name, &e);
		fuzz_check(h < 0 ? h : 0, &e, "cal_prog_variable");
		if (h < 0)
			return;
		rc = cal_eval_var(st, h, &v, &e);
		break;
	case CAL_FUNCTION:
		if (nparams > FUZZ_CAL_MAX_PARAMS)
			return;
		h = cal_prog_function(prog, name, nparams, &e);
		fuzz_check(h < 0 ? h : 0, &e, "cal_prog_function");
		if (h < 0)
			return;
		rc = cal_call(st, h, args, nparams, &v, &e);
		break;
	default:
		return;
	}
	fuzz_check(rc, &e, name);
	if (rc == ERR_OK && !isfinite(v))
		abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const double ray_args[4] = { 0.25, 0.5, 0.75, 1 };
	err_rec e;
	err_clear(&e);
	cal_prog *prog = cal_prog_new(NULL, &e);
	if (!prog)
		return 0;
	int rc = cal_prog_add_ray_vars(prog, &e);
	if (rc == ERR_OK) {
		rc = cal_prog_load_mem(prog, "fuzz.cal", (const char *)data,
			size, &e);
		fuzz_check(rc, &e, "cal_prog_load_mem");
	}
	if (rc == ERR_OK) {
		rc = cal_prog_link(prog, &e);
		fuzz_check(rc, &e, "cal_prog_link");
	}
	cal_state *st = rc == ERR_OK ? cal_state_new(prog, &e) : NULL;
	if (st) {
		cal_state_set_args(st, ray_args, 4);
		char name[256];
		int names = 0;
		for (size_t i = 0; i < size && names < FUZZ_CAL_NAMES; i++) {
			if (!name_start(data[i]) || (i > 0 && name_char(data[i - 1])))
				continue;
			size_t n = 0;
			while (i + n < size && n < sizeof name - 1 &&
			       name_char(data[i + n])) {
				name[n] = (char)data[i + n];
				n++;
			}
			name[n] = '\0';
			eval_name(prog, st, name);
			names++;
		}
		cal_state_free(st);
	}
	cal_prog_free(prog);
	return 0;
}
