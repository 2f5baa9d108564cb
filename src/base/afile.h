/*
 * afile.h -- output files that appear whole or not at all.
 *
 * afile_open creates a temporary file beside the destination (so the final
 * rename stays within one file system); the caller writes to af->fp (or,
 * for a library that writes through a descriptor, to af->fd, leaving fp
 * unused); afile_commit flushes, syncs, checks every error and renames it
 * into place; afile_abort (also safe after a failed commit, and twice)
 * removes it and leaves any existing destination untouched.  A path of
 * "-" writes to standard output instead (commit only flushes).
 *
 * What the destination already is decides the rest, as cp(1) would:
 *   a symbolic link     is followed (up to 40 links): its target is the
 *                       file replaced, the temporary beside the target;
 *   a directory         is refused ("is a directory");
 *   a FIFO, a device    (anything but a regular file) is written through,
 *                       opened without a temporary, never replaced: data
 *                       reaches it as it is written and abort cannot take
 *                       it back;
 *   a regular file      keeps its permission bits (and, when we may, its
 *                       owner and group); one without write permission for
 *                       us, or with no write bit at all (even for root), is
 *                       refused ("is not writable"), as cp does without -f.
 *
 * A batch (afile_batch) holds every output of one run: they are committed
 * together, all or none -- each is written, flushed and synced first; then
 * existing destinations are kept as hard links while the temporaries are
 * renamed, and put back if a rename fails.  A batch also lets a tool's
 * signal handler remove the temporaries (afile_batch_unlink_temps uses
 * only unlink, which is async-signal-safe); the library itself installs
 * no handler and keeps no global state: the batch belongs to main.
 */
#ifndef GONIO_AFILE_H
#define GONIO_AFILE_H

#include <signal.h>
#include <stdio.h>

#include "err.h"

typedef struct afile {
	FILE *fp;
	int fd;                 /* fp's descriptor; -1 once closed */
	char path[1024];        /* the file replaced (a symlink's target) */
	char tmp[1100];         /* "" when there is no temporary */
	char keep[1100];        /* a batch's hard link to the old file */
	volatile sig_atomic_t tmp_live; /* tmp names a file to remove */
	int is_stdout;
	int direct;             /* a FIFO or device, written in place */
} afile;

int afile_open(afile *af, const char *path, err_rec *e);
int afile_commit(afile *af, err_rec *e);
void afile_abort(afile *af);

#define AFILE_BATCH_MAX 16

typedef struct afile_batch {
	afile f[AFILE_BATCH_MAX];
	volatile sig_atomic_t n;        /* files opened */
} afile_batch;

void afile_batch_init(afile_batch *b);
/* Open the batch's next output; NULL (e filled) on failure. */
afile *afile_batch_open(afile_batch *b, const char *path, err_rec *e);
/* Commit every output or none; the batch is empty afterwards either way. */
int afile_batch_commit(afile_batch *b, err_rec *e);
/* Remove every temporary; safe after a commit and twice. */
void afile_batch_abort(afile_batch *b);
/* From a signal handler: unlink the temporaries, touch nothing else. */
void afile_batch_unlink_temps(const afile_batch *b);

#endif
