/*
 * fuzz_parse.c -- strict numbers (base/parse.h).
 *
 * The first byte picks the call and the range, the rest is the text.  An
 * accepted number must be in range and finite, and its text a plain
 * decimal: an optional sign, digits with an optional point (or a point and
 * digits), an optional exponent -- no blanks, no hex, no inf or nan.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"
#include "fuzz.h"

static int digits(const char **p)
{
	const char *s = *p;
	while (**p >= '0' && **p <= '9')
		++*p;
	return *p > s;
}

/* Whether text is a decimal number as the project accepts one. */
static int plain_decimal(const char *text, int whole)
{
	const char *p = text;
	if (*p == '+' || *p == '-')
		p++;
	int before = digits(&p), after = 0;
	if (!whole && *p == '.') {
		p++;
		after = digits(&p);
	}
	if (!before && !after)
		return 0;
	if (!whole && (*p == 'e' || *p == 'E')) {
		p++;
		if (*p == '+' || *p == '-')
			p++;
		if (!digits(&p))
			return 0;
	}
	return *p == '\0';
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const double lo[4] = { -HUGE_VAL, 0, 1e-6, -1 };
	static const double hi[4] = { HUGE_VAL, 1, 1e12, 1 };
	if (size < 1)
		return 0;
	int pick = data[0];
	char *text = fuzz_text(data + 1, size - 1);
	if (!text)
		return 0;
	err_rec e;
	err_clear(&e);
	int r = pick & 3, rc;
	if ((pick >> 2) % 3 == 0) {
		double v;
		rc = parse_real(text, "fuzz", lo[r], hi[r], &v, &e);
		if (rc == ERR_OK && (!isfinite(v) || v < lo[r] || v > hi[r] ||
		    !plain_decimal(text, 0)))
			abort();
	} else if ((pick >> 2) % 3 == 1) {
		long v, lmin = r & 1 ? 1 : -1000000, lmax = r & 2 ? 100 : 1L << 40;
		rc = parse_long(text, "fuzz", lmin, lmax, &v, &e);
		if (rc == ERR_OK && (v < lmin || v > lmax ||
		    !plain_decimal(text, 1)))
			abort();
	} else {
		double v[8];
		int count = -1, max = 1 + (pick >> 5);
		rc = parse_real_list(text, "fuzz", lo[r], hi[r], v, max, &count,
			&e);
		if (rc == ERR_OK) {
			if (count < 1 || count > max)
				abort();
			for (int i = 0; i < count; i++)
				if (!isfinite(v[i]) || v[i] < lo[r] || v[i] > hi[r])
					abort();
		}
	}
	fuzz_check(rc, &e, "parse");
	free(text);
	return 0;
}
