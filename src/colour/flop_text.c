/* Delimited text for the multi-angle reader (see flop_text_int.h). */
#include "flop_text_int.h"

#include <string.h>

const char flop_text_delimiters[4] = { ',', ';', '\t', ' ' };

static int
is_blank(char c)
{
	return c == ' ' || c == '\t';
}

/* Trim blanks at both ends of s in place. */
static char *
trim(char *s)
{
	char *end;

	while (is_blank(*s))
		s++;
	end = s + strlen(s);
	while (end > s && is_blank(end[-1]))
		*--end = '\0';
	return s;
}

/* Is c the end of a field under delim? (blank runs: any blank) */
static int
ends_field(char c, char delim)
{
	return delim == ' ' ? is_blank(c) : c == delim;
}

int
flop_text_split(char *line, char delim, char **f, unsigned char *padded,
	int max, int *n, const char **why)
{
	char *p = line;
	int k = 0;

	*n = 0;
	if (delim == ' ') {
		while (is_blank(*p))
			p++;
		if (*p == '\0')
			return 0;
	}
	for (;;) {
		char *start, *field = p;
		int quoted = 0;

		if (k == max) {
			*why = "too many fields";
			return -1;
		}
		while (is_blank(*p) && !ends_field(*p, delim))
			p++;
		if (*p == '"') {
			char *w;

			quoted = 1;
			start = w = ++p;
			for (;;) {
				if (*p == '\0') {
					*why = "unterminated quote";
					return -1;
				}
				if (*p == '"' && p[1] == '"') {
					*w++ = '"';
					p += 2;
				} else if (*p == '"') {
					p++;
					break;
				} else
					*w++ = *p++;
			}
			/* blanks after the closing quote, then the delimiter */
			while (is_blank(*p) && !ends_field(*p, delim))
				p++;
			if (*p != '\0' && !ends_field(*p, delim)) {
				*why = "text after a closing quote";
				return -1;
			}
			*w = '\0';
		} else {
			start = p;
			while (*p != '\0' && !ends_field(*p, delim))
				p++;
		}
		f[k++] = start;
		if (padded != NULL)
			padded[k - 1] = 0;
		if (*p == '\0') {
			if (!quoted) {
				f[k - 1] = trim(start);
				/* blanks ending the line are not the field's */
				if (padded != NULL && delim != ' ')
					padded[k - 1] = start != field;
			}
			break;
		}
		*p++ = '\0';
		if (!quoted) {
			size_t len = strlen(start);

			f[k - 1] = trim(start);
			if (padded != NULL && delim != ' ')
				padded[k - 1] = start != field || strlen(f[k - 1]) != len;
		}
		if (delim == ' ') {
			while (is_blank(*p))
				p++;
			if (*p == '\0')
				break;
		}
	}
	/* spreadsheets pad rows with empty fields */
	while (k > 0 && f[k - 1][0] == '\0')
		k--;
	*n = k;
	return 0;
}

int
flop_text_is_blank(const char *line)
{
	while (is_blank(*line))
		line++;
	return *line == '\0';
}

int
flop_text_is_comment(const char *line)
{
	while (is_blank(*line))
		line++;
	return *line == '#';
}

int
flop_text_sep_line(const char *line, char *delim)
{
	size_t n = strlen(line);

	if (n >= 2 && line[0] == '"' && line[n - 1] == '"') {
		line++;
		n -= 2;
	}
	if (n != 5 || strncmp(line, "sep=", 4) != 0)
		return 0;
	if (memchr(flop_text_delimiters, line[4], sizeof flop_text_delimiters)
	    == NULL)
		return 0;
	*delim = line[4];
	return 1;
}

const char *
flop_text_number(const char *text, char delim, char *buf, size_t size)
{
	const char *comma = strchr(text, ',');
	size_t n = strlen(text);

	if (delim == ',' || comma == NULL || strchr(comma + 1, ',') != NULL ||
	    strchr(text, '.') != NULL || n >= size)
		return text;
	memcpy(buf, text, n + 1);
	buf[comma - text] = '.';
	return buf;
}

const char *
flop_text_delimiter_name(char delim)
{
	switch (delim) {
	case ',':
		return "','";
	case ';':
		return "';'";
	case '\t':
		return "tab";
	default:
		return "blanks";
	}
}
