#include "parse.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int
is_digit(char c)
{
	return c >= '0' && c <= '9';
}

/*
 * The whole text is a decimal number: an optional sign, digits with at most
 * one '.', at least one digit, an optional exponent e[sign]digits.  No
 * blanks, no hexadecimal, no "inf" or "nan": strtod alone takes them all.
 */
int
parse_is_decimal(const char *text)
{
	const char *p = text;
	int digits = 0;

	if (p == NULL)
		return 0;
	if (*p == '+' || *p == '-')
		p++;
	for (; is_digit(*p); p++)
		digits++;
	if (*p == '.')
		for (p++; is_digit(*p); p++)
			digits++;
	if (digits == 0)
		return 0;
	if (*p == 'e' || *p == 'E') {
		p++;
		if (*p == '+' || *p == '-')
			p++;
		if (!is_digit(*p))
			return 0;
		while (is_digit(*p))
			p++;
	}
	return *p == '\0';
}

const char *
parse_real_problem(const char *text, double *out)
{
	double v;

	if (!parse_is_decimal(text))
		return "is not a number";
	errno = 0;
	v = strtod(text, NULL);
	if (errno == ERANGE && fabs(v) < DBL_MIN)
		return "is too small (underflows)";
	if (errno == ERANGE || !isfinite(v))
		return "is too large (overflows)";
	*out = v;
	return NULL;
}

int
parse_real(const char *text, const char *what, double lo, double hi,
	double *out, err_rec *e)
{
	const char *problem;
	double v;

	if (text == NULL || *text == '\0')
		return err_set(e, ERR_INPUT, "%s: missing number", what);
	if ((problem = parse_real_problem(text, &v)) != NULL)
		return err_set(e, ERR_INPUT, "%s: '%s' %s", what, text, problem);
	if (v < lo || v > hi)
		return err_set(e, ERR_INPUT, "%s: %s is out of range [%g, %g]",
			what, text, lo, hi);
	*out = v;
	return ERR_OK;
}

int
parse_long(const char *text, const char *what, long lo, long hi,
	long *out, err_rec *e)
{
	const char *p = text;
	char *end;
	long v;

	if (text == NULL || *text == '\0')
		return err_set(e, ERR_INPUT, "%s: missing number", what);
	if (*p == '+' || *p == '-')
		p++;
	if (!is_digit(*p))
		return err_set(e, ERR_INPUT, "%s: '%s' is not a whole number",
			what, text);
	errno = 0;
	v = strtol(text, &end, 10);
	if (*end != '\0')
		return err_set(e, ERR_INPUT, "%s: '%s' is not a whole number",
			what, text);
	if (errno == ERANGE || v < lo || v > hi)
		return err_set(e, ERR_INPUT, "%s: %s is out of range [%ld, %ld]",
			what, text, lo, hi);
	*out = v;
	return ERR_OK;
}

int
parse_real_list(const char *text, const char *what, double lo, double hi,
	double *out, int max, int *count, err_rec *e)
{
	char buf[64];
	const char *p = text;
	int n = 0;

	for (;;) {
		const char *comma = strchr(p, ',');
		size_t len = comma ? (size_t)(comma - p) : strlen(p);
		int rc;

		if (n == max)
			return err_set(e, ERR_INPUT, "%s: more than %d values",
				what, max);
		if (len >= sizeof buf)
			return err_set(e, ERR_INPUT, "%s: value too long", what);
		memcpy(buf, p, len);
		buf[len] = '\0';
		rc = parse_real(buf, what, lo, hi, &out[n], e);
		if (rc != ERR_OK)
			return rc;
		n++;
		if (comma == NULL)
			break;
		p = comma + 1;
	}
	*count = n;
	return ERR_OK;
}
