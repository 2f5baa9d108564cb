/*
 * parse.h -- strict number parsing for options and input files.
 *
 * A number is accepted only when the whole text is a decimal number
 * (parse_is_decimal: no leading or trailing blanks, no hexadecimal, no
 * "inf" or "nan"), its value is finite and not an underflow, and it lies in
 * [lo, hi].  The message names what was being parsed and says which of
 * these failed ("too small (underflows)", "too large (overflows)", "out of
 * range [lo, hi]").
 */
#ifndef GONIO_PARSE_H
#define GONIO_PARSE_H

#include "err.h"

/* Nonzero when all of text is [sign] digits [. digits] [e [sign] digits]
 * with at least one digit (".5" and "5." count). */
int parse_is_decimal(const char *text);

/* What is wrong with text as a number ("is not a number", "is too small
 * (underflows)", "is too large (overflows)"), or NULL with *out set: for
 * readers that word their own messages. */
const char *parse_real_problem(const char *text, double *out);

/* Parse text as a double in [lo, hi]; what names it in messages. */
int parse_real(const char *text, const char *what, double lo, double hi,
	double *out, err_rec *e);

/* Parse text as a whole number in [lo, hi]. */
int parse_long(const char *text, const char *what, long lo, long hi,
	long *out, err_rec *e);

/* Parse a comma-separated list of reals, at most max of them. */
int parse_real_list(const char *text, const char *what, double lo, double hi,
	double *out, int max, int *count, err_rec *e);

#endif
