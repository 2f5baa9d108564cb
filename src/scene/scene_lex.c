/*
 * scene_lex.c -- the scene reader's lexer.
 *
 * The input is cut into whitespace-separated words; counts and reals are
 * parsed strictly, with messages that quote at most QUOTE_MAX characters.
 */
#include "scene_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/parse.h"

/* Copy at most QUOTE_MAX characters of text for a message. */
void
scene_quote(char *out, size_t outsize, const char *text, size_t len)
{
	size_t i, n = len > QUOTE_MAX ? QUOTE_MAX : len;

	if (n >= outsize - 4)
		n = outsize - 4;
	for (i = 0; i < n; i++)
		out[i] = (unsigned char)text[i] < 0x20 ? '?' : text[i];
	if (n < len)
		memcpy(out + n, "...", 4);
	else
		out[n] = '\0';
}

int
scene_grow(void **arr, int *cap, int need, size_t elsize)
{
	void *p;
	int n;

	if (need <= *cap)
		return 0;
	n = *cap < 8 ? 8 : *cap;
	while (n < need) {
		if (n > (1 << 29))
			return -1;
		n *= 2;
	}
	p = realloc(*arr, (size_t)n * elsize);
	if (p == NULL)
		return -1;
	*arr = p;
	*cap = n;
	return 0;
}
int
scene_nomem(scene_reader *r)
{
	return err_set_at(r->e, ERR_NOMEM, r->file, r->line, "out of memory");
}

static int
is_space(int c)
{
	return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' ||
		c == '\f';
}

/* Skip white space; 1 when input remains.  Binary bytes are an error. */
int
scene_skip_space(scene_reader *r, int *rc)
{
	*rc = ERR_OK;
	while (r->p < r->end) {
		unsigned char c = (unsigned char)*r->p;

		if (c == '\n')
			r->line++;
		else if (!is_space(c)) {
			if (c < 0x20 || c == 0x7f) {
				*rc = err_set_at(r->e, ERR_INPUT, r->file, r->line,
					"unexpected byte 0x%02x (not a scene file?)",
					c);
				return 0;
			}
			return 1;
		}
		r->p++;
	}
	return 0;
}

/* The word w without its quotes, in a copy the scene owns. */
static int
unquote(scene_reader *r, scene_word *w)
{
	scene *s = r->s;
	char *out, quote = 0;
	size_t i, n = 0;

	if (scene_grow((void **)&s->words, &s->capwords, s->nwords + 1,
		sizeof *s->words) != 0 || (out = malloc(w->len + 1)) == NULL)
		return scene_nomem(r);
	for (i = 0; i < w->len; i++) {
		char c = w->p[i];

		if (quote && c == quote)
			quote = 0;
		else if (!quote && (c == '\'' || c == '"'))
			quote = c;
		else
			out[n++] = c;
	}
	out[n] = '\0';
	s->words[s->nwords++] = out;
	if (n == 0)
		return err_set_at(r->e, ERR_INPUT, r->file, w->line,
			"an empty quoted word");
	w->p = out;
	w->len = n;
	return ERR_OK;
}

/* Next word; ERR_OK with w->len 0 at the end of input. */
int
scene_next_word(scene_reader *r, scene_word *w)
{
	int rc, quoted = 0;
	char quote = 0;

	w->len = 0;
	w->line = r->line;
	if (!scene_skip_space(r, &rc))
		return rc;
	w->p = r->p;
	w->line = r->line;
	/* quotes (' or ") may enclose any part of a word, blanks too, and
	 * are not part of it (Radiance's fgetword; ies2rad quotes names) */
	while (r->p < r->end && (quote || !is_space((unsigned char)*r->p))) {
		unsigned char c = (unsigned char)*r->p;

		if (c == '\n')
			return err_set_at(r->e, ERR_INPUT, r->file, w->line,
				"%c without its closing %c on the same line", quote,
				quote);
		if ((c < 0x20 && c != '\t') || c == 0x7f)
			return err_set_at(r->e, ERR_INPUT, r->file, r->line,
				"unexpected byte 0x%02x (not a scene file?)", c);
		if (quote && c == quote)
			quote = 0;
		else if (!quote && (c == '\'' || c == '"'))
			quote = c, quoted = 1;
		r->p++;
	}
	if (quote)
		return err_set_at(r->e, ERR_INPUT, r->file, w->line,
			"%c without its closing %c", quote, quote);
	w->len = (size_t)(r->p - w->p);
	r->last = w->line;
	return quoted ? unquote(r, w) : ERR_OK;
}

int
scene_word_is(const scene_word *w, const char *s)
{
	return strlen(s) == w->len && memcmp(w->p, s, w->len) == 0;
}

char *
scene_word_dup(const scene_word *w)
{
	char *s = malloc(w->len + 1);

	if (s != NULL) {
		memcpy(s, w->p, w->len);
		s[w->len] = '\0';
	}
	return s;
}

/* Read one word that must exist; what names it for the message. */
int
scene_need_word(scene_reader *r, scene_word *w, const char *what,
	const char *prim)
{
	int rc = scene_next_word(r, w);

	if (rc != ERR_OK)
		return rc;
	if (w->len == 0)
		return err_set_at(r->e, ERR_INPUT, r->file, r->last,
			"unexpected end of input: %s of '%s' missing", what, prim);
	return ERR_OK;
}

int
scene_read_count(scene_reader *r, const char *what, const char *prim, long *n)
{
	char buf[32], q[QUOTE_MAX + 4];
	err_rec pe;
	scene_word w;
	int rc = scene_need_word(r, &w, what, prim);

	if (rc != ERR_OK)
		return rc;
	if (w.len >= sizeof buf) {
		scene_quote(q, sizeof q, w.p, w.len);
		return err_set_at(r->e, ERR_INPUT, r->file, w.line,
			"%s of '%s': '%s' is not a count", what, prim, q);
	}
	memcpy(buf, w.p, w.len);
	buf[w.len] = '\0';
	if (parse_long(buf, what, 0, SCENE_MAX_ARGS, n, &pe) != ERR_OK)
		return err_set_at(r->e, ERR_INPUT, r->file, w.line,
			"%s of '%s': '%s' is not a count (0 to %ld)", what, prim,
			buf, SCENE_MAX_ARGS);
	return ERR_OK;
}

int
scene_read_real(scene_reader *r, const char *prim, long i, double *v)
{
	char buf[72], q[QUOTE_MAX + 4];
	const char *problem;
	scene_word w;
	int rc = scene_need_word(r, &w, "real argument", prim);

	if (rc != ERR_OK)
		return rc;
	scene_quote(q, sizeof q, w.p, w.len);
	if (w.len >= sizeof buf)
		return err_set_at(r->e, ERR_INPUT, r->file, w.line,
			"real argument %ld of '%s': '%s' is not a number", i + 1,
			prim, q);
	memcpy(buf, w.p, w.len);
	buf[w.len] = '\0';
	if ((problem = parse_real_problem(buf, v)) != NULL)
		return err_set_at(r->e, ERR_INPUT, r->file, w.line,
			"real argument %ld of '%s': '%s' %s", i + 1, prim, q, problem);
	return ERR_OK;
}

