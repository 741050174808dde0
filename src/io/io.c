/* io.c: format detection, paths, stdin/stdout and atomic writes; the codec
 * work is done by the adapters (io_exr.cpp, io_png.c, io_hdr.c). */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "envmap/io.h"

/* stdin is slurped only when it cannot be seeked; cap it like a file. */
#define STDIN_MAX ((size_t)1 << 33)

void em_read_opts_init(struct em_read_opts *o)
{
	o->max_texels = EM_IMAGE_DEFAULT_CAP;
	o->threads = 0;
}

void em_write_opts_init(struct em_write_opts *o)
{
	memset(o, 0, sizeof *o);
	o->png_depth = 8;
	o->png_level = -1;
	o->exr_envmap = -1;
}

void em_image_meta_init(struct em_image_meta *m)
{
	memset(m, 0, sizeof *m);
	m->exr_envmap = -1;
}

enum em_format em_io_sniff(const unsigned char *h, size_t len)
{
	if (len >= 4 && h[0] == 0x76 && h[1] == 0x2f && h[2] == 0x31 && h[3] == 0x01)
		return EM_FORMAT_EXR;
	if (len >= 4 && h[0] == 0x89 && h[1] == 'P' && h[2] == 'N' && h[3] == 'G')
		return EM_FORMAT_PNG;
	if (len >= 2 && h[0] == '#' && h[1] == '?')
		return EM_FORMAT_HDR;
	if (len >= 3 && h[0] == 0xff && h[1] == 0xd8 && h[2] == 0xff)
		return EM_FORMAT_JPEG;
	return EM_FORMAT_NONE;
}

static const struct {
	const char *name;
	enum em_format f;
} formats[] = {
	{ "exr", EM_FORMAT_EXR }, { "png", EM_FORMAT_PNG },
	{ "hdr", EM_FORMAT_HDR }, { "pic", EM_FORMAT_HDR },
	{ "rgbe", EM_FORMAT_HDR },
};

enum em_format em_io_format_parse(const char *name)
{
	for (size_t i = 0; name && i < sizeof formats / sizeof formats[0]; i++)
		if (strcasecmp(name, formats[i].name) == 0)
			return formats[i].f;
	return EM_FORMAT_NONE;
}

enum em_format em_io_format_from_path(const char *path)
{
	const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
	if (!dot || (slash && dot < slash))
		return EM_FORMAT_NONE;
	return em_io_format_parse(dot + 1);
}

const char *em_io_format_name(enum em_format f)
{
	switch (f) {
	case EM_FORMAT_EXR: return "exr";
	case EM_FORMAT_PNG: return "png";
	case EM_FORMAT_HDR: return "hdr";
	case EM_FORMAT_JPEG: return "jpeg";
	case EM_FORMAT_TGA: return "tga";
	default: return "none";
	}
}

/* Details read like the rest of envmap's messages: "no space left on
 * device", not strerror's capital (acronyms such as "IDAT" stay). */
static enum em_err tidy(enum em_err e, char *detail, size_t n)
{
	if (e != EM_OK && n > 0)
		em_detail_tidy(detail);
	return e;
}

static enum em_err fail(char *detail, size_t n, enum em_err e, const char *what)
{
	em_detail(detail, n, "%s", what);
	return e;
}

static enum em_err fail_errno(char *detail, size_t n, int err)
{
	return fail(detail, n, EM_ERR_IO, strerror(err));
}

/* Reads a non-seekable stream whole, for adapters that need to seek. */
static FILE *slurp(FILE *in, char **mem, char *detail, size_t n, enum em_err *e)
{
	size_t cap = 1 << 20, len = 0;
	char *buf = malloc(cap);
	for (;;) {
		if (!buf) {
			*e = fail(detail, n, EM_ERR_NOMEM, "out of memory reading stdin");
			return NULL;
		}
		size_t got = fread(buf + len, 1, cap - len, in);
		len += got;
		if (got == 0)
			break;
		if (len == cap) {
			if (cap >= STDIN_MAX) {
				free(buf);
				*e = fail(detail, n, EM_ERR_RANGE, "input larger than 8 GiB");
				return NULL;
			}
			char *nb = realloc(buf, cap *= 2);
			if (!nb)
				free(buf);
			buf = nb;
		}
	}
	if (ferror(in)) {
		free(buf);
		*e = fail_errno(detail, n, errno ? errno : EIO);
		return NULL;
	}
	FILE *f = len ? fmemopen(buf, len, "rb") : NULL;
	if (!f) {
		free(buf);
		*e = len ? fail_errno(detail, n, errno)
			 : fail(detail, n, EM_ERR_FORMAT, "empty input");
		return NULL;
	}
	*mem = buf;
	return f;
}

static enum em_err load(const char *path, const struct em_read_opts *o,
		       struct em_image *img, struct em_image_meta *meta,
		       char *detail, size_t n);

enum em_err em_io_load(const char *path, const struct em_read_opts *o,
		       struct em_image *img, struct em_image_meta *meta,
		       char *detail, size_t n)
{
	return tidy(load(path, o, img, meta, detail, n), detail, n);
}

static enum em_err load(const char *path, const struct em_read_opts *o,
		       struct em_image *img, struct em_image_meta *meta,
		       char *detail, size_t n)
{
	struct em_read_opts defaults;
	if (!o) {
		em_read_opts_init(&defaults);
		o = &defaults;
	}
	img->width = img->height = 0;
	img->px = NULL;
	em_image_meta_init(meta);
	bool is_stdin = strcmp(path, "-") == 0;
	FILE *f = is_stdin ? stdin : fopen(path, "rb");
	char *mem = NULL;
	enum em_err e = EM_OK;
	if (!f)
		return fail_errno(detail, n, errno);
	struct stat st;
	if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
		e = fail(detail, n, EM_ERR_IO, "is a directory");
		goto out;
	}
	if (fseeko(f, 0, SEEK_CUR) != 0) {
		FILE *m = slurp(f, &mem, detail, n, &e);
		if (!m)
			goto out;
		f = m;
	}
	unsigned char head[4];
	size_t got = fread(head, 1, sizeof head, f);
	if (ferror(f)) {
		e = fail_errno(detail, n, errno ? errno : EIO);
		goto out;
	}
	if (got == 0) {
		e = fail(detail, n, EM_ERR_FORMAT, "empty file");
		goto out;
	}
	if (fseeko(f, -(off_t)got, SEEK_CUR) != 0) {
		e = fail_errno(detail, n, errno);
		goto out;
	}
	enum em_format fmt = em_io_sniff(head, got);
	/* TGA has no magic number: its extension says it */
	const char *dot = strrchr(path, '.');
	if (fmt == EM_FORMAT_NONE && dot && strcasecmp(dot, ".tga") == 0)
		fmt = EM_FORMAT_TGA;
	switch (fmt) {
	case EM_FORMAT_EXR: e = em_exr_read(f, o, img, meta, detail, n); break;
	case EM_FORMAT_PNG: e = em_png_read(f, o, img, meta, detail, n); break;
	case EM_FORMAT_HDR: e = em_hdr_read(f, o, img, meta, detail, n); break;
	case EM_FORMAT_JPEG:
	case EM_FORMAT_TGA:
		e = em_ldr_read(f, o, img, meta, detail, n);
		meta->format = fmt;
		snprintf(meta->compression, sizeof meta->compression, "%s",
			 em_io_format_name(fmt));
		break;
	default:
		e = fail(detail, n, EM_ERR_FORMAT,
			 "not an exr, png, radiance hdr, jpeg or tga image");
	}
out:
	if (f && (f != stdin))
		fclose(f);
	free(mem);
	return e;
}

/* The temporary files being written, for em_io_cleanup() from a signal
 * handler (unlink and rename are async-signal-safe): one for a plain
 * save, up to six staged ones (the faces), renamed together by
 * em_io_commit. A slot's name is complete before its flag is set. */
#define PENDING_MAX 8
static char pending_tmp[PENDING_MAX][PATH_MAX];
static char staged_path[PENDING_MAX][PATH_MAX];
static volatile sig_atomic_t pending[PENDING_MAX];
static volatile sig_atomic_t staged[PENDING_MAX];
static volatile sig_atomic_t committing;

void em_io_cleanup(void)
{
	for (int i = 0; i < PENDING_MAX; i++) {
		if (!pending[i])
			continue;
		/* once a commit has begun the set is complete: finish it
		 * rather than leave some targets new and some old */
		if (committing && staged[i])
			rename(pending_tmp[i], staged_path[i]);
		else
			unlink(pending_tmp[i]);
		pending[i] = 0;
	}
}

static int claim_slot(const char *tmp)
{
	for (int i = 0; i < PENDING_MAX; i++) {
		if (pending[i])
			continue;
		memcpy(pending_tmp[i], tmp, PATH_MAX);
		staged[i] = 0;
		atomic_signal_fence(memory_order_seq_cst);
		pending[i] = 1;
		atomic_signal_fence(memory_order_seq_cst);
		return i;
	}
	return -1;
}

static void release_slot(int i, bool remove)
{
	if (remove)
		unlink(pending_tmp[i]);
	atomic_signal_fence(memory_order_seq_cst);
	pending[i] = 0;
	staged[i] = 0;
}

void em_io_discard(void)
{
	for (int i = 0; i < PENDING_MAX; i++)
		if (pending[i] && staged[i])
			release_slot(i, true);
}

enum em_err em_io_commit(const char **failed, char *detail, size_t n)
{
	enum em_err e = EM_OK;
	if (failed)
		*failed = NULL;
	committing = 1;
	atomic_signal_fence(memory_order_seq_cst);
	for (int i = 0; i < PENDING_MAX; i++) {
		if (!pending[i] || !staged[i])
			continue;
		if (e == EM_OK && rename(pending_tmp[i], staged_path[i]) != 0) {
			e = tidy(fail_errno(detail, n, errno), detail, n);
			if (failed)
				*failed = staged_path[i];
		}
		/* after a failure the rest are removed */
		release_slot(i, e != EM_OK);
	}
	atomic_signal_fence(memory_order_seq_cst);
	committing = 0;
	return e;
}

static const float *image_rows(void *ctx, int y0, int n, float *scratch,
			       enum em_err *err)
{
	(void)n;
	(void)scratch;
	(void)err;
	return em_image_at(ctx, 0, y0);
}

void em_rows_from_image(struct em_rows *r, const struct em_image *img)
{
	r->width = img->width;
	r->height = img->height;
	r->get = image_rows;
	r->ctx = (void *)img;
}

static bool rows_of(struct em_rows *r, const struct em_image *img)
{
	if (!img || !img->px)
		return false;
	em_rows_from_image(r, img);
	return true;
}

enum em_err em_exr_write(FILE *f, const struct em_image *img,
			 const struct em_write_opts *o, long *clamped,
			 char *detail, size_t n)
{
	struct em_rows r;
	if (!rows_of(&r, img))
		return fail(detail, n, EM_ERR_INVALID, "no image to write");
	return em_exr_write_rows(f, &r, o, clamped, detail, n);
}

enum em_err em_png_write(FILE *f, const struct em_image *img,
			 const struct em_write_opts *o, char *detail, size_t n)
{
	struct em_rows r;
	if (!rows_of(&r, img))
		return fail(detail, n, EM_ERR_INVALID, "no image to write");
	return em_png_write_rows(f, &r, o, detail, n);
}

enum em_err em_hdr_write(FILE *f, const struct em_image *img,
			 const struct em_write_opts *o, char *detail, size_t n)
{
	struct em_rows r;
	if (!rows_of(&r, img))
		return fail(detail, n, EM_ERR_INVALID, "empty image");
	return em_hdr_write_rows(f, &r, o, detail, n);
}

static enum em_err write_fmt(FILE *f, enum em_format fmt,
			     const struct em_rows *rows,
			     const struct em_write_opts *o, long *clamped,
			     char *detail, size_t n)
{
	switch (fmt) {
	case EM_FORMAT_EXR: return em_exr_write_rows(f, rows, o, clamped, detail, n);
	case EM_FORMAT_PNG: return em_png_write_rows(f, rows, o, detail, n);
	case EM_FORMAT_HDR: return em_hdr_write_rows(f, rows, o, detail, n);
	default: return fail(detail, n, EM_ERR_INVALID, "unknown output format");
	}
}

enum em_err em_io_save(const char *path, enum em_format fmt,
		       const struct em_image *img, const struct em_write_opts *o,
		       long *clamped, char *detail, size_t n)
{
	struct em_rows r;
	if (!rows_of(&r, img))
		return fail(detail, n, EM_ERR_INVALID, "no image to write");
	return em_io_save_rows(path, fmt, &r, o, clamped, detail, n);
}

static enum em_err save_rows(const char *path, enum em_format fmt,
			     const struct em_rows *img,
			     const struct em_write_opts *o, long *clamped,
			     bool stage, char *detail, size_t n);

enum em_err em_io_save_rows(const char *path, enum em_format fmt,
			    const struct em_rows *img,
			    const struct em_write_opts *o, long *clamped,
			    char *detail, size_t n)
{
	return tidy(save_rows(path, fmt, img, o, clamped, false, detail, n),
		    detail, n);
}

enum em_err em_io_stage_rows(const char *path, enum em_format fmt,
			     const struct em_rows *img,
			     const struct em_write_opts *o, long *clamped,
			     char *detail, size_t n)
{
	return tidy(save_rows(path, fmt, img, o, clamped, true, detail, n),
		    detail, n);
}

/* Writes straight into an existing file that is not a regular one. */
static enum em_err write_in_place(const char *path, enum em_format fmt,
				  const struct em_rows *img,
				  const struct em_write_opts *o, long *clamped,
				  char *detail, size_t n)
{
	int fd = open(path, O_WRONLY | O_NOCTTY);
	if (fd < 0)
		return fail_errno(detail, n, errno);
	FILE *f = fdopen(fd, "wb");
	if (!f) {
		int err = errno;
		close(fd);
		return fail_errno(detail, n, err);
	}
	errno = 0;
	enum em_err e = write_fmt(f, fmt, img, o, clamped, detail, n);
	if (e == EM_OK && (fflush(f) != 0 || ferror(f)))
		e = fail_errno(detail, n, errno ? errno : EIO);
	if (fclose(f) != 0 && e == EM_OK)
		e = fail_errno(detail, n, errno);
	return e;
}

static enum em_err save_rows(const char *path, enum em_format fmt,
			     const struct em_rows *img,
			     const struct em_write_opts *o, long *clamped,
			     bool stage, char *detail, size_t n)
{
	struct em_write_opts defaults;
	if (!o) {
		em_write_opts_init(&defaults);
		o = &defaults;
	}
	if (clamped)
		*clamped = 0;
	if (strcmp(path, "-") == 0) {
		enum em_err e = write_fmt(stdout, fmt, img, o, clamped, detail, n);
		if (e == EM_OK && fflush(stdout) != 0)
			e = fail_errno(detail, n, errno);
		return e;
	}
	enum em_err e;
	struct stat st;
	if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
		return fail(detail, n, EM_ERR_IO, "is a directory");
	/* A device or a FIFO (/dev/null, /dev/full, a named pipe) is written
	 * in place: renaming a file over it would replace the node itself
	 * (as root, /dev/null by a regular file). */
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
		return write_in_place(path, fmt, img, o, clamped, detail, n);
	/* A symbolic link stays one: the file it names is replaced. */
	char real[PATH_MAX];
	if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode) && realpath(path, real))
		path = real;
	/* Temporary file next to the target, so rename() is atomic. */
	const char *slash = strrchr(path, '/');
	size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
	const char *base = slash ? slash + 1 : path;
	if (*base == '\0')
		return fail(detail, n, EM_ERR_INVALID, "output path names a directory");
	char tmp[PATH_MAX];
	/* ".NAME.tmp-XXXXXX" shows whose it is; a name near NAME_MAX (255)
	 * gets a short one instead */
	const char *tbase = strlen(base) > 200 ? "envmap" : base;
	if (snprintf(tmp, sizeof tmp, "%.*s.%s.tmp-XXXXXX", (int)dirlen, path,
		     tbase) >= (int)sizeof tmp)
		return fail(detail, n, EM_ERR_RANGE, "output path too long");
	if (stage && strlen(path) >= PATH_MAX)
		return fail(detail, n, EM_ERR_RANGE, "output path too long");
	int slot = claim_slot(tmp);
	if (slot < 0)
		return fail(detail, n, EM_ERR_INVALID, "too many outputs at once");
	char *t = pending_tmp[slot];
	int fd = mkstemp(t);
	if (fd < 0) {
		e = fail_errno(detail, n, errno);
		release_slot(slot, false);
		return e;
	}
	FILE *f = fdopen(fd, "wb");
	if (!f) {
		e = fail_errno(detail, n, errno);
		close(fd);
		goto fail;
	}
	e = write_fmt(f, fmt, img, o, clamped, detail, n);
	if (e == EM_OK && (fflush(f) != 0 || ferror(f) || fsync(fd) != 0))
		e = fail_errno(detail, n, errno ? errno : EIO);
	if (fclose(f) != 0 && e == EM_OK)
		e = fail_errno(detail, n, errno);
	if (e != EM_OK)
		goto fail;
	/* mkstemp makes 0600; give the file the mode a plain create would. */
	mode_t um = umask(0);
	umask(um);
	if (stat(path, &st) == 0)
		chmod(t, st.st_mode & 07777);
	else
		chmod(t, 0666 & ~um);
	if (stage) {
		/* complete: em_io_commit renames it with the others */
		memcpy(staged_path[slot], path, strlen(path) + 1);
		atomic_signal_fence(memory_order_seq_cst);
		staged[slot] = 1;
		return EM_OK;
	}
	if (rename(t, path) != 0) {
		e = fail_errno(detail, n, errno);
		goto fail;
	}
	release_slot(slot, false);
	return EM_OK;
fail:
	release_slot(slot, true);
	return e;
}
