/*
 * flop_text_int.h -- delimited text as instruments and spreadsheets write it,
 * for the multi-angle reader (internal to src/colour).
 *
 * A line is split at one delimiter: ',', ';', '\t', or ' ' for runs of
 * blanks and tabs.  A field may be quoted with "...", in which "" is one
 * quote and the delimiter is text; blanks around a field are trimmed.
 * Empty fields at the end of a line (spreadsheets pad rows with them) are
 * dropped.  Numbers may use a decimal comma when the delimiter is not ','.
 */
#ifndef GONIO_FLOP_TEXT_INT_H
#define GONIO_FLOP_TEXT_INT_H

#include <stddef.h>

#define FLOP_TEXT_MAX_FIELDS 1024

/* The delimiters tried in this order when a file does not say: ',', ';',
 * tab, blank runs. */
extern const char flop_text_delimiters[4];

/* Split line in place at delim.  Fields go to f (at most max); *n is their
 * count.  padded (may be NULL) gets 1 for an unquoted field that had
 * blanks before it, or after it before a delimiter, when delim is not
 * blank runs: a number must stand alone in its field.  Returns 0, or -1
 * with a static reason in *why. */
int flop_text_split(char *line, char delim, char **f, unsigned char *padded,
	int max, int *n, const char **why);

/* A comment line: its first non-blank character is '#'. */
int flop_text_is_comment(const char *line);

/* A blank line (nothing but blanks and tabs). */
int flop_text_is_blank(const char *line);

/* Excel's "sep=X" first line (optionally quoted): 1 and *delim, else 0. */
int flop_text_sep_line(const char *line, char *delim);

/* Copy a number into buf (size) with a decimal comma made a point when
 * delim is not ','; the text as is otherwise.  For parse_real. */
const char *flop_text_number(const char *text, char delim, char *buf,
	size_t size);

/* The name of a delimiter for messages: "','", "';'", "tab", "blanks". */
const char *flop_text_delimiter_name(char delim);

#endif
