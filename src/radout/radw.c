/*
 * radw.c -- Radiance material primitives as text.
 */
#include "radw.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* Reals per line of the real-argument block. */
#define RADW_PER_LINE 6

static int
write_failed(err_rec *e)
{
	if (errno == 0)
		errno = EIO;
	return err_set(e, ERR_SYSTEM, "cannot write the material: %s",
		strerror(errno));
}

/* A character that may not stand at position first (1) or later (0) of
 * a word. */
static int
word_bad(char c, int first)
{
	return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' ||
		c == '\f' || c == '"' || c == '\'' || c == '!' ||
		(first && c == '#');
}

int
radw_word_ok(const char *s)
{
	const char *p;

	if (s == NULL || *s == '\0')
		return 0;
	for (p = s; *p != '\0'; p++)
		if (word_bad(*p, p == s))
			return 0;
	return 1;
}

void
radw_word_make(const char *s, char *out, size_t size)
{
	size_t i;

	snprintf(out, size, "%s", s != NULL && *s != '\0' ? s : "_");
	for (i = 0; out[i] != '\0'; i++)
		if (word_bad(out[i], i == 0))
			out[i] = '_';
}

/* A word Radiance reads back as one token. */
int
radw_check_word(const char *what, const char *s, err_rec *e)
{
	if (s == NULL || *s == '\0')
		return err_set(e, ERR_INPUT, "empty %s", what);
	if (!radw_word_ok(s))
		return err_set(e, ERR_INPUT, "%s '%s' contains whitespace, "
			"a quote or '!', or begins with '#'", what, s);
	return ERR_OK;
}

int
radw_comment(FILE *fp, const char *text, err_rec *e)
{
	const char *p = text;

	errno = 0;
	do {
		size_t n = strcspn(p, "\n");

		if (fprintf(fp, "# %.*s\n", (int)n, p) < 0)
			return write_failed(e);
		p += n;
		if (*p == '\n')
			p++;
	} while (*p != '\0');
	return ERR_OK;
}

int
radw_primitive(FILE *fp, const char *modifier, const char *type,
	const char *id, int nstr, const char *const *str, int nreal,
	const double *real, err_rec *e)
{
	int i, rc;

	if ((rc = radw_check_word("modifier", modifier, e)) != ERR_OK ||
	    (rc = radw_check_word("material type", type, e)) != ERR_OK ||
	    (rc = radw_check_word("identifier", id, e)) != ERR_OK)
		return rc;
	if (nstr < 0 || nstr > RADW_MAX_ARGS || nreal < 0 ||
	    nreal > RADW_MAX_ARGS)
		return err_set(e, ERR_INPUT, "%s '%s': %d strings and %d reals "
			"(at most %d each)", type, id, nstr, nreal, RADW_MAX_ARGS);
	for (i = 0; i < nstr; i++)
		if ((rc = radw_check_word("string argument", str[i], e)) != ERR_OK)
			return rc;
	for (i = 0; i < nreal; i++)
		if (!isfinite(real[i]))
			return err_set(e, ERR_INPUT, "%s '%s': real argument %d "
				"is not finite", type, id, i + 1);
	errno = 0;
	if (fprintf(fp, "%s %s %s\n%d", modifier, type, id, nstr) < 0)
		return write_failed(e);
	for (i = 0; i < nstr; i++)
		if (fprintf(fp, " %s", str[i]) < 0)
			return write_failed(e);
	if (fprintf(fp, "\n0\n%d", nreal) < 0)
		return write_failed(e);
	for (i = 0; i < nreal; i++) {
		/* continuation lines indented under the first real */
		const char *sep = i > 0 && i % RADW_PER_LINE == 0 ? "\n   " : " ";

		if (fprintf(fp, "%s%.12g", sep, real[i]) < 0)
			return write_failed(e);
	}
	if (fprintf(fp, "\n\n") < 0)
		return write_failed(e);
	return ERR_OK;
}

static int
check_colour(const char *type, const char *id, const double rgb[3],
	double spec, err_rec *e)
{
	int k;

	for (k = 0; k < 3; k++)
		if (!(rgb[k] >= 0.0 && rgb[k] <= 1.0))
			return err_set(e, ERR_INPUT, "%s '%s': colour %g is not in "
				"[0, 1]", type, id, rgb[k]);
	if (!(spec >= 0.0 && spec <= 1.0))
		return err_set(e, ERR_INPUT, "%s '%s': specularity %g is not in "
			"[0, 1]", type, id, spec);
	return ERR_OK;
}

int
radw_plastic(FILE *fp, const char *id, int metal, const double rgb[3],
	double spec, double rough, err_rec *e)
{
	const char *type = metal ? "metal" : "plastic";
	double r[5];
	int rc;

	if ((rc = check_colour(type, id, rgb, spec, e)) != ERR_OK)
		return rc;
	if (!(rough >= 0.0))
		return err_set(e, ERR_INPUT, "%s '%s': roughness %g is negative",
			type, id, rough);
	r[0] = rgb[0]; r[1] = rgb[1]; r[2] = rgb[2];
	r[3] = spec;
	r[4] = rough;
	return radw_primitive(fp, "void", type, id, 0, NULL, 5, r, e);
}

int
radw_plastic2(FILE *fp, const char *id, int metal, const double u[3],
	const double rgb[3], double spec, double urough, double vrough,
	err_rec *e)
{
	const char *type = metal ? "metal2" : "plastic2";
	char ubuf[3][32];
	const char *str[4];
	double r[6];
	int rc, k;

	if ((rc = check_colour(type, id, rgb, spec, e)) != ERR_OK)
		return rc;
	if (!(urough > 0.0 && vrough > 0.0))
		return err_set(e, ERR_INPUT, "%s '%s': roughnesses %g and %g must "
			"be positive", type, id, urough, vrough);
	for (k = 0; k < 3; k++) {
		if (!isfinite(u[k]))
			return err_set(e, ERR_INPUT, "%s '%s': the direction u is "
				"not finite", type, id);
		snprintf(ubuf[k], sizeof ubuf[k], "%.12g", u[k]);
		str[k] = ubuf[k];
	}
	if (u[0] == 0.0 && u[1] == 0.0 && u[2] == 0.0)
		return err_set(e, ERR_INPUT, "%s '%s': the direction u is 0",
			type, id);
	str[3] = ".";
	r[0] = rgb[0]; r[1] = rgb[1]; r[2] = rgb[2];
	r[3] = spec;
	r[4] = urough;
	r[5] = vrough;
	return radw_primitive(fp, "void", type, id, 4, str, 6, r, e);
}

int
radw_func(FILE *fp, const char *id, int metal, const char *refl,
	const char *funcfile, const double rgb[3], double spec,
	const double *args, int nargs, err_rec *e)
{
	const char *type = metal ? "metfunc" : "plasfunc";
	const char *str[2];
	double r[RADW_MAX_ARGS];
	int rc, k;

	if ((rc = check_colour(type, id, rgb, spec, e)) != ERR_OK)
		return rc;
	if (nargs < 0 || nargs > RADW_MAX_ARGS - 4)
		return err_set(e, ERR_INPUT, "%s '%s': %d function arguments "
			"(at most %d)", type, id, nargs, RADW_MAX_ARGS - 4);
	str[0] = refl;
	str[1] = funcfile;
	r[0] = rgb[0]; r[1] = rgb[1]; r[2] = rgb[2];
	r[3] = spec;
	for (k = 0; k < nargs; k++)
		r[4 + k] = args[k];
	return radw_primitive(fp, "void", type, id, 2, str, 4 + nargs, r, e);
}

int
radw_brtdfunc(FILE *fp, const char *id, const radw_brtd *b, err_rec *e)
{
	const char *str[10];
	double r[RADW_MAX_ARGS];
	int k;

	if (b->nargs < 0 || b->nargs > RADW_MAX_ARGS - 9)
		return err_set(e, ERR_INPUT, "BRTDfunc '%s': %d function "
			"arguments (at most %d)", id, b->nargs, RADW_MAX_ARGS - 9);
	for (k = 0; k < 3; k++) {
		str[k] = b->mirror[k];
		str[3 + k] = b->trans[k];
		str[6 + k] = b->brtd[k];
		r[k] = b->front[k];
		r[3 + k] = b->back[k];
		r[6 + k] = b->diffuse_trans[k];
	}
	str[9] = b->funcfile;
	for (k = 0; k < b->nargs; k++)
		r[9 + k] = b->args[k];
	return radw_primitive(fp, "void", "BRTDfunc", id, 10, str,
		9 + b->nargs, r, e);
}
