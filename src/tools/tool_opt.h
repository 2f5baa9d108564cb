/*
 * tool_opt.h -- the tools' command lines as data: a table of options
 * (name, kind, destination, range, help sentence) from which one parser
 * reads argv and -h / --help prints the option list.
 *
 * Options and operands may come in any order ("vtrace s.rad -o s.hdr");
 * "--" ends the options, and "-" alone is an operand.  A tool may take a
 * fixed number of leading operands as they are (the generators, whose
 * expressions may begin with '-').
 */
#ifndef GONIO_TOOL_OPT_H
#define GONIO_TOOL_OPT_H

#include "base/err.h"

enum tool_opt_kind {
	TOOL_FLAG,      /* int: set to ival, or 1 when ival is 0 */
	TOOL_REAL,      /* double[nval], each in [lo, hi] */
	TOOL_INT,       /* int, a whole number in [lo, hi] */
	TOOL_STRING,    /* const char *, one word */
	TOOL_STRINGS,   /* repeatable: const char *[max], count in *seen */
	TOOL_CHOICE,    /* int: the index of the word in choices, or
	                   values[index] when values is given */
	TOOL_CALL,      /* fn(o, arg) with arg[0] the option, then nval
	                   words; fn finds its data in o->dest */
	TOOL_OLD,       /* an old name of new_name: a note on stderr, then
	                   read as new_name */
	TOOL_IGNORED    /* another program's option, read with its nval
	                   words (numbers when numbers is set) and ignored:
	                   help, why, goes to stderr */
};

struct tool_opt;
/* A callback: the option is arg[0], its words arg[1..nval]; ERR_OK or a
 * status with the message in e (the parser prefixes the program). */
typedef int (*tool_opt_fn)(const struct tool_opt *o, char **arg,
	err_rec *e);

typedef struct tool_opt {
	const char *name;       /* "-d"; NULL ends a table */
	enum tool_opt_kind kind;
	void *dest;
	int nval;               /* words after the name (REAL, CALL) */
	int numbers;            /* CALL: the words are numbers (for the
	                           count in messages) */
	double lo, hi;          /* REAL, INT */
	const char *metavar;    /* the words, for the help: "r g b" */
	const char *help;       /* one sentence */
	const char *const *choices;     /* CHOICE: NULL-terminated */
	const int *values;      /* CHOICE: optional */
	int ival;               /* FLAG */
	tool_opt_fn fn;         /* CALL */
	int *seen;              /* optional: set to 1 when given; the count
	                           for STRINGS */
	int max;                /* STRINGS: capacity of dest */
	const char *new_name;   /* OLD */
} tool_opt;

typedef struct tool_cmd {
	const char *prog;
	const char *operands;   /* for the usage line: "[scene.rad ...]" */
	const char *about;      /* what the tool does, one sentence */
	tool_opt *shared;       /* optional, listed first: options the tool
	                           shares (the material's); NULL-ended */
	tool_opt *opts;         /* the tool's own; ends with a NULL name */
	int lead;               /* leading operands taken as they are */
	int min_ops, max_ops;   /* operand counts; max_ops < 0: any */
	const char *more;       /* optional text after the option list */
} tool_cmd;

/* Exit statuses of tool_parse besides 0 (go on) and 1 (a usage error,
 * with its message printed). */
#define TOOL_DONE (-1)  /* help printed: exit with tool_close_stdout */

/*
 * Read argv by the table.  On 0 the operands are (*ops)[0..*nops-1], in
 * their order on the command line (free *ops).  TOOL_DONE after -h or
 * --help; 1 after a message naming the option (an unknown one, a missing
 * value, a number out of range), with a hint to --help.
 */
int tool_parse(const tool_cmd *c, int argc, char **argv, char ***ops,
	int *nops);

/* Print the usage line and the option list (for -h and --help). */
void tool_help(const tool_cmd *c);

/* Print "prog: msg" and the hint to --help; returns 1. */
int tool_usage_error(const tool_cmd *c, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

#endif
