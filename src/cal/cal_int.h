/*
 * cal_int.h -- internals shared by the cal_*.c files.
 *
 * Expressions are trees of cal_node.  The parser leaves names as
 * CAL_OP_NAME; cal_prog_link rewrites every node in place into an operation
 * on an index (parameter, external, definition, built-in) or CAL_OP_BAD,
 * which evaluates to a reference error.
 */
#ifndef GONIO_CAL_INT_H
#define GONIO_CAL_INT_H

#include <stdint.h>

#include "cal.h"

enum cal_op {
	CAL_OP_CONST,
	CAL_OP_PARAM,        /* lazily evaluated argument: index */
	CAL_OP_PARAM_STRICT, /* argument evaluated before the call: index */
	CAL_OP_EXT,          /* external: index */
	CAL_OP_VAR,          /* variable: definition index */
	CAL_OP_CALL,         /* user function: definition index, kids = args */
	CAL_OP_BUILTIN,      /* fn = enum cal_builtin, kids = args */
	CAL_OP_IF,
	CAL_OP_SELECT,
	CAL_OP_NEG,
	CAL_OP_ADD,
	CAL_OP_SUB,
	CAL_OP_MUL,
	CAL_OP_DIV,
	CAL_OP_POW,
	CAL_OP_PCALL,        /* call of a function argument: index = parameter */
	CAL_OP_FREF,         /* a function given as an argument: definition */
	CAL_OP_FPARAM,       /* a function argument passed on: index = parameter */
	CAL_OP_NAME,         /* before link: index = symbol, aux = 1 when called */
	CAL_OP_BAD           /* after link: fn = enum cal_bad, index = symbol */
};

enum cal_builtin {
	CAL_FN_MIN, CAL_FN_MAX, CAL_FN_SQRT, CAL_FN_EXP, CAL_FN_LOG,
	CAL_FN_LOG10, CAL_FN_SIN, CAL_FN_COS, CAL_FN_TAN, CAL_FN_ASIN,
	CAL_FN_ACOS, CAL_FN_ATAN, CAL_FN_ATAN2, CAL_FN_FLOOR, CAL_FN_CEIL,
	CAL_FN_RAND, CAL_FN_ERF, CAL_FN_ERFC, CAL_FN_NOISE3, CAL_FN_NOISE3X,
	CAL_FN_NOISE3Y, CAL_FN_NOISE3Z, CAL_FN_FNOISE3, CAL_FN_ARG,
	CAL_FN_IF, CAL_FN_SELECT
};

enum cal_bad {
	CAL_BAD_UNDEF_VAR,     /* undefined variable 'x' */
	CAL_BAD_UNDEF_FUNC,    /* undefined function 'f' */
	CAL_BAD_NOT_FUNC,      /* 'x' is a variable, called with arguments */
	CAL_BAD_EXT_CALLED,    /* 'Dx' is a ray parameter, called */
	CAL_BAD_FUNC_AS_VAR,   /* function 'f' used without arguments */
	CAL_BAD_FEW_ARGS,      /* 'f' takes aux arguments, value given */
	CAL_BAD_NOT_FUNC_ARG   /* argument aux of 'f' must name a function */
};

typedef struct cal_node cal_node;
struct cal_node {
	unsigned char op;      /* enum cal_op */
	unsigned char fn;      /* enum cal_builtin or enum cal_bad */
	unsigned short height; /* 1 for a leaf */
	int nkid;
	int index;
	int aux;
	int file;              /* index into prog->files */
	int line;
	double value;          /* CAL_OP_CONST; CAL_OP_BAD: arguments given */
	cal_node *kid[];
};

typedef struct cal_def {
	int sym;
	int is_func;
	int is_const;          /* defined with ':' */
	int nparams;
	int file, line;
	cal_node *body;
	/* filled by link */
	int height;            /* body height, for the evaluation budget */
	long size;             /* body nodes, for the work budget */
	int ray_dep;           /* depends on externals or arg() */
	const cal_node *bad;   /* a reachable reference error, or NULL */
	uint64_t strict;       /* parameters every evaluation of the body uses */
	uint64_t fparams;      /* parameters that take a function (link) */
} cal_def;

typedef struct cal_sym {
	char *name;
	int def;               /* definition index or -1 */
	int ext;               /* external index or -1 */
} cal_sym;

struct cal_prog {
	cal_limits lim;
	cal_sym *syms;
	int nsyms, capsyms;
	int *hash;             /* open addressing, symbol index or -1 */
	int hashcap;
	cal_def *defs;
	int ndefs, capdefs;
	int *ext_sym;
	int next, capext;
	char **files;
	int nfiles, capfiles;
	char **path;
	int npath;
	err_rec *warn;
	size_t nwarn, capwarn;
	long nnodes;
	int linked;
	int max_params;
};

typedef struct cal_frame cal_frame;
struct cal_frame {
	const cal_frame *caller;   /* where the argument expressions live */
	cal_node *const *args;
	double *vals;
	unsigned char *done;
};

typedef struct cal_cache {
	double value;
	uint64_t stamp;            /* clock: valid; clock + 1: being evaluated */
} cal_cache;

struct cal_state {
	const cal_prog *prog;
	double *ext;
	cal_cache *cache;
	uint64_t clock;            /* even; advances by 2 per ray */
	double *stack;
	unsigned char *done;
	size_t sp, cap;
	int depth;
	long frames;
	long work;                 /* nodes this top-level evaluation may visit */
	const double *args;
	int nargs;
	int fault;                 /* status of the first error, 0 when none */
	int fault_file;
	int fault_line;
	char fault_msg[200];
	cal_stats stats;
};

/* cal_prog.c */
int cal_sym_intern(cal_prog *prog, const char *name, size_t len, err_rec *err);
int cal_sym_find(const cal_prog *prog, const char *name, size_t len);
int cal_add_file(cal_prog *prog, const char *name, err_rec *err);
int cal_add_warning(cal_prog *prog, int file, int line, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
void cal_node_free(cal_prog *prog, cal_node *n);
const char *cal_file_name(const cal_prog *prog, int file);
void cal_describe_bad(const cal_prog *prog, const cal_node *n, char *buf,
	size_t size);
int cal_report_bad(const cal_prog *prog, const cal_node *n, err_rec *err);

/* cal_parse.c */
typedef struct cal_parsed_def {
	int sym, is_func, is_const, nparams, line;
	cal_node *body;
} cal_parsed_def;
int cal_parse_defs(cal_prog *prog, int file, const char *text, size_t len,
	cal_parsed_def **defs, int *ndefs, err_rec *err);
int cal_parse_expr(const cal_prog *prog, const char *text, size_t len,
	cal_node **out, err_rec *err);
cal_node *cal_node_new(long *count, long max, int op, int nkid);

/*
 * A bound on the C stack of one expression level: cal_eval's frame plus
 * the largest helper between two levels (call_user, force, eval_builtin).
 * gcc -fstack-usage gives 128 bytes at -O2, 208 at -O0 and 288 under
 * ASan at -O1 on x86-64; test_cal's stack test proves the bound at the
 * limits.
 */
#if defined(__SANITIZE_ADDRESS__)
#define CAL_FRAME_BYTES 768
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CAL_FRAME_BYTES 768
#endif
#endif
#ifndef CAL_FRAME_BYTES
#define CAL_FRAME_BYTES 256
#endif
/* The error path (vsnprintf) and the entry functions, once per evaluation. */
#define CAL_STACK_SLACK (64u << 10)

/* cal_link.c */
int cal_resolve(const cal_prog *prog, cal_node *n, cal_prog *wprog);
int cal_node_height(cal_node *n);
long cal_node_count(const cal_node *n);
const cal_node *cal_find_bad(const cal_prog *prog, const cal_node *n);

/* cal_eval.c */
double cal_eval(cal_state *st, const cal_frame *fr, const cal_node *n);
void cal_fault(cal_state *st, int code, const cal_node *n, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
void cal_state_reset(cal_state *st);
int cal_state_result(cal_state *st, double v, double *result, err_rec *err);
int cal_state_alloc(cal_state *st, const cal_prog *prog, err_rec *err);
void cal_state_release(cal_state *st);

/* cal_lib.c */
typedef struct cal_builtin_info {
	const char *name;
	int min_args, max_args;    /* max -1: any number */
	int fn;                    /* enum cal_builtin */
	int ray_dep;               /* value depends on the state (arg) */
} cal_builtin_info;
extern const cal_builtin_info cal_builtins[];   /* ends with name NULL */
const cal_builtin_info *cal_builtin_find(const char *name);
extern const char cal_library_text[];
/* The library is the first input of every program. */
#define CAL_LIBRARY_FILE 0
extern const char *const cal_ray_var_names[];
double cal_rand(double x);
double cal_noise3(double x, double y, double z);
double cal_noise3_partial(double x, double y, double z, int axis);
double cal_fnoise3(double x, double y, double z);

#endif
