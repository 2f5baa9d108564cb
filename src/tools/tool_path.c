/*
 * tool_path.c -- where the tools look for .cal files: RAYPATH, then the
 * cal folder installed with them.
 *
 * The installed folder is compiled in (TOOL_BINDIR and TOOL_CALDIR come
 * from the Makefile's BINDIR and SHAREDIR through tool_paths.h).  A copy
 * installed under a staging root (make install DESTDIR=root) runs from
 * root/BINDIR; it then searches root/SHAREDIR/cal first, so a staged or
 * moved tree finds its own files without RAYPATH.
 */
#include "tool.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tool_paths.h"

/* The staging root of the running executable: its folder with TOOL_BINDIR
 * cut off the end.  0 when it does not run from such a folder (a build
 * tree), from TOOL_BINDIR itself, or the system cannot say (no /proc). */
static int
staged_root(char *root, size_t size)
{
	char exe[4096];
	const char *bindir = TOOL_BINDIR;
	size_t blen = strlen(bindir), dlen;
	ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
	char *slash;

	if (n <= 0 || blen == 0 || bindir[0] != '/')
		return 0;
	exe[n] = '\0';
	if ((slash = strrchr(exe, '/')) == NULL)
		return 0;
	*slash = '\0';
	dlen = (size_t)(slash - exe);
	if (dlen <= blen || strcmp(exe + dlen - blen, bindir) != 0 ||
	    dlen - blen >= size)
		return 0;
	memcpy(root, exe, dlen - blen);
	root[dlen - blen] = '\0';
	return 1;
}

const char *
tool_raypath(void)
{
	static char path[16384];
	const char *env = getenv("RAYPATH");
	char root[4096];
	int n;

	if (env == NULL || env[0] == '\0')
		env = ".";
	if (staged_root(root, sizeof root))
		n = snprintf(path, sizeof path, "%s:%s%s:%s", env, root,
			TOOL_CALDIR, TOOL_CALDIR);
	else
		n = snprintf(path, sizeof path, "%s:%s", env, TOOL_CALDIR);
	/* A RAYPATH too long to extend is used as it is. */
	return n > 0 && (size_t)n < sizeof path ? path : env;
}
