/*
 * tool_out.c -- a tool's outputs and the signals that end a run: on
 * SIGINT, SIGTERM or SIGHUP the temporaries of the guarded batch are
 * removed before the signal takes its usual course.  The pointer is the
 * tool's own state (one run, one batch); the library keeps none.
 */
#include "tool.h"

#include <signal.h>
#include <string.h>

static afile_batch *volatile guarded;

static void
on_signal(int sig)
{
	afile_batch *b = guarded;

	if (b != NULL)
		afile_batch_unlink_temps(b);
	/* SA_RESETHAND restored the default: end as the signal would */
	raise(sig);
}

void
tool_guard_outputs(afile_batch *b)
{
	static const int sigs[] = { SIGINT, SIGTERM, SIGHUP };
	struct sigaction sa;
	size_t i;

	guarded = b;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sa.sa_flags = SA_RESETHAND;
	sigemptyset(&sa.sa_mask);
	for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
		sigaction(sigs[i], &sa, NULL);
}
