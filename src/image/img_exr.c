/*
 * img_exr.c -- OpenEXR through the OpenEXR 3 core C API.
 *
 * The library does its I/O through our callbacks on a descriptor we own,
 * so writes go to the temporary beside the destination and its messages go
 * into our error record instead of stderr.
 */
#include "image/img_int.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <openexr.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define HALF_MAX 65504.0f

typedef struct exr_io {
	int fd;
	int io_errno;
	char msg[256];       /* the library's first complaint */
} exr_io;

static void
on_exr_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
	void *ud = NULL;
	exr_io *io;

	(void)code;
	if (exr_get_user_data(ctxt, &ud) != EXR_ERR_SUCCESS || ud == NULL)
		return;
	io = ud;
	if (io->msg[0] == '\0')
		snprintf(io->msg, sizeof io->msg, "%s", msg);
}

static int64_t
write_fd(exr_const_context_t ctxt, void *ud, const void *buffer, uint64_t sz,
	uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
	exr_io *io = ud;
	const char *p = buffer;
	uint64_t done = 0;

	(void)ctxt;
	(void)error_cb;
	while (done < sz) {
		ssize_t n = pwrite(io->fd, p + done, (size_t)(sz - done),
			(off_t)(offset + done));
		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0) {
			io->io_errno = n < 0 ? errno : EIO;
			return -1;
		}
		done += (uint64_t)n;
	}
	return (int64_t)sz;
}

static int64_t
read_fd(exr_const_context_t ctxt, void *ud, void *buffer, uint64_t sz,
	uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
	exr_io *io = ud;
	char *p = buffer;
	uint64_t done = 0;

	(void)ctxt;
	(void)error_cb;
	while (done < sz) {
		ssize_t n = pread(io->fd, p + done, (size_t)(sz - done),
			(off_t)(offset + done));
		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0) {
			io->io_errno = errno;
			return -1;
		}
		if (n == 0)
			break;
		done += (uint64_t)n;
	}
	return (int64_t)done;
}

static int64_t
size_fd(exr_const_context_t ctxt, void *ud)
{
	exr_io *io = ud;
	struct stat st;

	(void)ctxt;
	if (fstat(io->fd, &st) != 0 || !S_ISREG(st.st_mode))
		return -1;
	return (int64_t)st.st_size;
}

/* Turn a library failure into a status and message. */
static int
exr_fail(err_rec *e, const exr_io *io, exr_result_t r, int code,
	const char *what, const char *name)
{
	const char *why = io->msg[0] != '\0' ? io->msg
		: exr_get_default_error_message(r);

	if (r == EXR_ERR_OUT_OF_MEMORY)
		return err_set(e, ERR_NOMEM, "out of memory %s '%s'", what, name);
	if (io->io_errno != 0) {
		errno = io->io_errno;
		return err_set_errno(e, what, name);
	}
	if (code == ERR_INPUT)
		return err_set_at(e, code, name, 0, "bad OpenEXR file: %s", why);
	return err_set(e, code, "%s '%s': %s", what, name, why);
}

static int
channel_index(const char *name)
{
	if (name == NULL || name[0] == '\0' || name[1] != '\0')
		return -1;
	switch (name[0]) {
	case 'R': return 0;
	case 'G': return 1;
	case 'B': return 2;
	default: return -1;
	}
}

/* ---- writing ----------------------------------------------------------- */

static int
write_exr(exr_io *io, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	static const exr_attr_chromaticities_t rec709 = {
		0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f
	};
	static const char *const channel_names[3] = { "R", "G", "B" };
	exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
	exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
	exr_context_t ctx = NULL;
	exr_pixel_type_t ptype = opts->exr_pixel == IMG_EXR_FLOAT
		? EXR_PIXEL_FLOAT : EXR_PIXEL_HALF;
	exr_compression_t comp = opts->exr_compression == IMG_EXR_NONE
		? EXR_COMPRESSION_NONE : opts->exr_compression == IMG_EXR_PIZ
		? EXR_COMPRESSION_PIZ : EXR_COMPRESSION_ZIP;
	size_t w = (size_t)im->width, plane;
	float *stage = NULL;
	char *text = NULL;
	int32_t lines = 0;
	int part = 0, c, y, started = 0, rc = ERR_OK;
	exr_result_t r;

	init.error_handler_fn = on_exr_error;
	init.user_data = io;
	init.write_fn = write_fd;
	if ((text = img_join_text(opts, e)) == NULL)
		return ERR_NOMEM;
	r = exr_start_write(&ctx, name, EXR_WRITE_FILE_DIRECTLY, &init);
	if (r != EXR_ERR_SUCCESS) {
		free(text);
		return exr_fail(e, io, r, ERR_SYSTEM, "cannot write", name);
	}
	if ((r = exr_add_part(ctx, NULL, EXR_STORAGE_SCANLINE, &part))
			!= EXR_ERR_SUCCESS
		|| (r = exr_initialize_required_attr_simple(ctx, part, im->width,
			im->height, comp)) != EXR_ERR_SUCCESS)
		goto fail;
	for (c = 0; c < 3; c++)
		if ((r = exr_add_channel(ctx, part, channel_names[c], ptype,
			EXR_PERCEPTUALLY_LINEAR, 1, 1)) != EXR_ERR_SUCCESS)
			goto fail;
	if ((r = exr_attr_set_chromaticities(ctx, part, "chromaticities",
			&rec709)) != EXR_ERR_SUCCESS
		|| (r = exr_attr_set_string(ctx, part, "comments", text))
			!= EXR_ERR_SUCCESS
		|| (r = exr_write_header(ctx)) != EXR_ERR_SUCCESS
		|| (r = exr_get_scanlines_per_chunk(ctx, part, &lines))
			!= EXR_ERR_SUCCESS)
		goto fail;
	if (lines < 1 || lines > 256) {
		rc = err_set(e, ERR_SYSTEM, "cannot write '%s': unexpected %d "
			"lines per chunk", name, (int)lines);
		goto done;
	}
	plane = w * (size_t)lines;
	if ((stage = malloc(3 * plane * sizeof *stage)) == NULL) {
		rc = err_set(e, ERR_NOMEM, "out of memory writing '%s'", name);
		goto done;
	}
	for (y = 0; y < im->height; y += lines) {
		exr_chunk_info_t ci;
		int16_t k;
		size_t j, x;

		if ((r = exr_write_scanline_chunk_info(ctx, part, y, &ci))
			!= EXR_ERR_SUCCESS)
			goto fail;
		if (ci.height < 1 || ci.height > lines || ci.start_y != y) {
			rc = err_set(e, ERR_SYSTEM, "cannot write '%s': unexpected "
				"chunk layout", name);
			goto done;
		}
		/* Planar staging; half saturates rather than overflowing. */
		for (j = 0; j < (size_t)ci.height; j++)
			for (x = 0; x < w; x++) {
				const float *px = im->rgb + 3 * (((size_t)y + j) * w + x);
				for (c = 0; c < 3; c++) {
					float v = (float)((double)px[c] *
						opts->exposure);
					if (ptype == EXR_PIXEL_HALF)
						v = v > HALF_MAX ? HALF_MAX
							: v < -HALF_MAX ? -HALF_MAX : v;
					stage[(size_t)c * plane + j * w + x] = v;
				}
			}
		r = started ? exr_encoding_update(ctx, part, &ci, &enc)
			: exr_encoding_initialize(ctx, part, &ci, &enc);
		if (r != EXR_ERR_SUCCESS)
			goto fail;
		for (k = 0; k < enc.channel_count; k++) {
			exr_coding_channel_info_t *ch = &enc.channels[k];
			int idx = channel_index(ch->channel_name);

			if (idx < 0) {
				rc = err_set(e, ERR_SYSTEM, "cannot write '%s': "
					"unexpected channel", name);
				goto done;
			}
			ch->encode_from_ptr = (const uint8_t *)(stage
				+ (size_t)idx * plane);
			ch->user_pixel_stride = (int32_t)sizeof(float);
			ch->user_line_stride = (int32_t)(w * sizeof(float));
			ch->user_data_type = EXR_PIXEL_FLOAT;
			ch->user_bytes_per_element = (int16_t)sizeof(float);
		}
		if (!started) {
			started = 1;
			if ((r = exr_encoding_choose_default_routines(ctx, part,
				&enc)) != EXR_ERR_SUCCESS)
				goto fail;
		}
		if ((r = exr_encoding_run(ctx, part, &enc)) != EXR_ERR_SUCCESS)
			goto fail;
	}
	goto done;
fail:
	rc = exr_fail(e, io, r, ERR_SYSTEM, "cannot write", name);
done:
	if (started)
		exr_encoding_destroy(ctx, &enc);
	r = exr_finish(&ctx);
	if (rc == ERR_OK && r != EXR_ERR_SUCCESS)
		rc = exr_fail(e, io, r, ERR_SYSTEM, "cannot write", name);
	free(stage);
	free(text);
	return rc;
}

/* OpenEXR writes through the descriptor. */
int
img_exr_write_af(afile *af, const char *name, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	exr_io io;

	memset(&io, 0, sizeof io);
	io.fd = af->fd;
	return write_exr(&io, name, im, opts, e);
}

int
img_write_exr(const char *path, const img_image *im,
	const img_write_opts *opts, err_rec *e)
{
	return img_write_file(path, im, opts, img_exr_write_af, e);
}

/* ---- reading ----------------------------------------------------------- */

static int
read_exr(exr_io *io, const char *name, img_image *im, char **text,
	err_rec *e)
{
	exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
	exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
	exr_context_t ctx = NULL;
	const exr_attr_chlist_t *chl = NULL;
	const char *comments = NULL;
	exr_attr_box2i_t dw;
	exr_storage_t storage;
	int32_t lines = 0, clen = 0;
	int64_t w, h;
	int rc = ERR_OK, parts = 0, i, started = 0, found = 0;
	exr_result_t r;
	long y;

	init.error_handler_fn = on_exr_error;
	init.user_data = io;
	init.read_fn = read_fd;
	init.size_fn = size_fd;
	init.max_image_width = IMG_MAX_DIM;
	init.max_image_height = IMG_MAX_DIM;
	init.flags = EXR_CONTEXT_FLAG_DISABLE_CHUNK_RECONSTRUCTION;
	r = exr_start_read(&ctx, name, &init);
	if (r != EXR_ERR_SUCCESS)
		return exr_fail(e, io, r, ERR_INPUT, "cannot read", name);
	if ((r = exr_get_count(ctx, &parts)) != EXR_ERR_SUCCESS
		|| (r = exr_get_storage(ctx, 0, &storage)) != EXR_ERR_SUCCESS
		|| (r = exr_get_data_window(ctx, 0, &dw)) != EXR_ERR_SUCCESS
		|| (r = exr_get_channels(ctx, 0, &chl)) != EXR_ERR_SUCCESS
		|| (r = exr_get_scanlines_per_chunk(ctx, 0, &lines))
			!= EXR_ERR_SUCCESS)
		goto fail;
	if (storage != EXR_STORAGE_SCANLINE) {
		rc = err_set_at(e, ERR_INPUT, name, 0, "only scanline OpenEXR "
			"files are read");
		goto done;
	}
	w = (int64_t)dw.max.x - dw.min.x + 1;
	h = (int64_t)dw.max.y - dw.min.y + 1;
	if ((rc = img_check_size(w < 0 ? 0 : (long)w, h < 0 ? 0 : (long)h, name,
		e)) != ERR_OK)
		goto done;
	/* Not even DWA on a flat picture packs 16384 pixels into a byte; a
	 * file that would have to is refused before anything is allocated. */
	if ((rc = img_check_room((long)w, (long)h, (double)w * (double)h /
		16384.0, img_file_bytes(io->fd), name, e)) != ERR_OK)
		goto done;
	for (i = 0; i < chl->num_channels; i++) {
		const exr_attr_chlist_entry_t *ce = &chl->entries[i];
		int idx = channel_index(ce->name.str);

		if (idx < 0)
			continue;
		if (ce->x_sampling != 1 || ce->y_sampling != 1) {
			rc = err_set_at(e, ERR_INPUT, name, 0, "subsampled channel "
				"'%s' is not supported", ce->name.str);
			goto done;
		}
		found |= 1 << idx;
	}
	if (found != 7) {
		rc = err_set_at(e, ERR_INPUT, name, 0, "no R, G and B channels");
		goto done;
	}
	if (lines < 1) {
		rc = err_set_at(e, ERR_INPUT, name, 0, "bad OpenEXR file: %d "
			"lines per chunk", (int)lines);
		goto done;
	}
	if (text != NULL) {
		r = exr_attr_get_string(ctx, 0, "comments", &clen, &comments);
		if (r != EXR_ERR_SUCCESS || comments == NULL || clen < 0)
			clen = 0;
		if ((*text = malloc((size_t)clen + 1)) == NULL) {
			rc = err_set(e, ERR_NOMEM, "out of memory");
			goto done;
		}
		if (clen > 0)
			memcpy(*text, comments, (size_t)clen);
		(*text)[clen] = '\0';
	}
	if ((rc = img_alloc(im, (int)w, (int)h, e)) != ERR_OK)
		goto done;
	for (y = dw.min.y; y <= dw.max.y; y += lines) {
		exr_chunk_info_t ci;
		int16_t k;

		if ((r = exr_read_scanline_chunk_info(ctx, 0, (int)y, &ci))
			!= EXR_ERR_SUCCESS)
			goto fail;
		if (ci.start_y < dw.min.y || ci.height < 1
			|| (int64_t)ci.start_y - dw.min.y + ci.height > h
			|| ci.width != w) {
			rc = err_set_at(e, ERR_INPUT, name, 0, "bad OpenEXR file: "
				"chunk outside the data window");
			goto done;
		}
		r = started ? exr_decoding_update(ctx, 0, &ci, &dec)
			: exr_decoding_initialize(ctx, 0, &ci, &dec);
		if (r != EXR_ERR_SUCCESS)
			goto fail;
		started = 1;
		for (k = 0; k < dec.channel_count; k++) {
			exr_coding_channel_info_t *ch = &dec.channels[k];
			int idx = channel_index(ch->channel_name);

			if (idx < 0) {
				ch->decode_to_ptr = NULL;
				continue;
			}
			ch->decode_to_ptr = (uint8_t *)(im->rgb + 3 * (size_t)w
				* (size_t)(ci.start_y - dw.min.y) + idx);
			ch->user_pixel_stride = (int32_t)(3 * sizeof(float));
			ch->user_line_stride = (int32_t)(3 * sizeof(float) * (size_t)w);
			ch->user_data_type = EXR_PIXEL_FLOAT;
			ch->user_bytes_per_element = (int16_t)sizeof(float);
		}
		/* Routines depend on the channel layout, the same every chunk;
		 * choosing them again is cheap and keeps update's resets harmless. */
		if ((r = exr_decoding_choose_default_routines(ctx, 0, &dec))
				!= EXR_ERR_SUCCESS
			|| (r = exr_decoding_run(ctx, 0, &dec)) != EXR_ERR_SUCCESS)
			goto fail;
	}
	goto done;
fail:
	rc = exr_fail(e, io, r, ERR_INPUT, "cannot read", name);
done:
	if (started)
		exr_decoding_destroy(ctx, &dec);
	exr_finish(&ctx);
	if (rc != ERR_OK) {
		img_free(im);
		if (text != NULL) {
			free(*text);
			*text = NULL;
		}
	}
	return rc;
}

int
img_read_exr(const char *path, img_image *im, img_read_info *info,
	err_rec *e)
{
	exr_io io;
	char *text = NULL;
	int rc;

	im->width = im->height = 0;
	im->rgb = NULL;
	img_info_reset(info, IMG_FORMAT_EXR);
	memset(&io, 0, sizeof io);
	if ((io.fd = open(path, O_RDONLY)) < 0)
		return err_set_errno(e, "cannot open", path);
	rc = read_exr(&io, path, im, info != NULL ? &text : NULL, e);
	close(io.fd);
	if (rc == ERR_OK && info != NULL)
		info->text = text;
	return rc;
}
