/* io.h: reading and writing images. io.c detects formats, handles paths,
 * stdin/stdout and atomic writes; one adapter per format does the codec
 * work, each describing itself by a row of io's format table (private:
 * src/io/format.h):
 *   io_exr.cpp  OpenEXR (C++ API; the 3.1.5 C core cannot read DWAA/DWAB)
 *   io_png.c    libpng
 *   io_hdr.c    Radiance .hdr through stb_image / stb_image_write
 *   io_ldr.c    JPEG and TGA through stb_image (read only: bake's textures)
 *   io_ktx2.c, io_ktx.c, io_dds.c  KTX 2.0, KTX 1.1 and DDS (DX10) cube
 *               maps with mip levels, half or float (no library)
 * Every question about formats below is answered from that table.
 * Failures are reported through a struct em_diag (envmap/diag.h): the
 * error's file is the path, its text a short lowercase phrase such as
 * "truncated scanline 12". */
#ifndef ENVMAP_IO_H
#define ENVMAP_IO_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "envmap/diag.h"
#include "envmap/err.h"
#include "envmap/image.h"
#include "envmap/tonemap.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The formats; JPEG and TGA are read only (bake's textures). */
enum em_format {
	EM_FORMAT_NONE = 0, EM_FORMAT_EXR, EM_FORMAT_PNG, EM_FORMAT_HDR,
	EM_FORMAT_JPEG, EM_FORMAT_TGA,
	EM_FORMAT_KTX2, EM_FORMAT_KTX, EM_FORMAT_DDS, /* cube containers */
};

enum em_exr_compression {
	EM_EXR_DEFAULT = 0, /* zip */
	EM_EXR_NONE, EM_EXR_RLE, EM_EXR_ZIPS, EM_EXR_ZIP, EM_EXR_PIZ,
	EM_EXR_PXR24, EM_EXR_B44, EM_EXR_B44A, EM_EXR_DWAA, EM_EXR_DWAB,
};

/* What a format's files can hold (em_io_format_can). */
enum em_format_cap {
	EM_FORMAT_CAP_FLOAT = 1 << 0,      /* values beyond 0..1 (half, float, rgbe) */
	EM_FORMAT_CAP_8BIT = 1 << 1,       /* 8-bit sRGB channels */
	EM_FORMAT_CAP_16BIT = 1 << 2,      /* 16-bit sRGB channels */
	EM_FORMAT_CAP_ALPHA = 1 << 3,
	EM_FORMAT_CAP_LAYOUT = 1 << 4,     /* the envmapLayout text */
	EM_FORMAT_CAP_EXR_ENVMAP = 1 << 5, /* OpenEXR's envmap attribute */
	EM_FORMAT_CAP_CUBE_CHAIN = 1 << 6, /* a cube with mip levels (KTX2, KTX,
					    * DDS): written by em_io_save_chain */
};

/* How em_io_format_list names the formats. */
enum em_format_list {
	EM_FORMAT_LIST_WRITABLE = 1 << 0, /* only those envmap can write */
	EM_FORMAT_LIST_EXT = 1 << 1,      /* ".exr" (main extension), not "exr" */
	EM_FORMAT_LIST_TITLE = 1 << 2,    /* "radiance hdr", not "hdr" */
	EM_FORMAT_LIST_OR = 1 << 3,       /* "a, b or c", not "a, b, c" */
};

#define EM_DETAIL_MAX 160
#define EM_META_TEXT 64
#define EM_META_BAKE 1024 /* the envmapBake text, with its NUL */

/* What a file said about itself, for `info` and layout detection. */
struct em_image_meta {
	enum em_format format;
	int channels;                  /* as stored: 1 Y, 2 YA, 3 RGB, 4 RGBA */
	char pixel_type[EM_META_TEXT]; /* "half", "float", "uint", "8-bit", "16-bit", "rgbe" */
	char compression[EM_META_TEXT];/* "zip", "dwab", "deflate", "rle", ... */
	char layout[EM_META_TEXT];     /* envmapLayout attribute / tEXt, or "" */
	int exr_envmap;                /* OpenEXR `envmap` attribute: 0 latlong,
					* 1 cube, -1 absent */
	bool tiled;                    /* EXR only */
	int levels;                    /* mip levels in the file (KTX2, KTX,
					* DDS); 0 for formats without */
	char bake[EM_META_BAKE];       /* EXR's envmapBake attribute (bake.h's
					* record of what made the file), or "" */
};

struct em_read_opts {
	int64_t max_texels; /* cap checked before any allocation; <= 0: the
			     * default, EM_IMAGE_DEFAULT_CAP (2^28) */
	int threads;        /* codec threads (OpenEXR's pool); 0: all cores */
	int level;          /* containers with mip levels: which to read
			     * (0: the largest); EM_ERR_RANGE past the last */
};

struct em_write_opts {
	bool alpha;          /* write RGBA (else RGB) */
	bool exr_float;      /* EXR: 32-bit float (else half) */
	enum em_exr_compression exr_compression;
	int png_depth;       /* 8 or 16 */
	int png_level;       /* zlib level 0..9; < 0: default (fast, 2) */
	enum em_tonemap tonemap; /* PNG: the curve from linear colour to
				  * 0..1, before the sRGB encoding; EXR and
				  * HDR store linear values and ignore it */
	const char *layout;  /* recorded as envmapLayout (EXR attribute, PNG
			      * tEXt), or NULL */
	int exr_envmap;      /* write OpenEXR's `envmap` attribute: 0 latlong,
			      * 1 cube, -1 none */
	int threads;         /* codec threads; 0: all cores */
	const char *writer;  /* the program, recorded where a format has a
			      * place for it (KTX2's KTXwriter); NULL:
			      * "envmap" */
	const char *bake;    /* EXR: recorded as the envmapBake text (bake.h's
			      * record of a bake), or NULL */
};

/* Rows of an image for the writers, pulled top to bottom in bands, so a
 * resampled target never has to exist whole in memory. */
struct em_rows {
	int width, height;
	/* Rows y0 .. y0 + n - 1 (RGBA float, rows contiguous): a pointer
	 * into the producer's own memory, or scratch (room for n rows)
	 * after filling it; NULL on failure with *err set. */
	const float *(*get)(void *ctx, int y0, int n, float *scratch,
			    enum em_err *err);
	void *ctx;
};

/* Rows of an existing image (no copying). */
void em_rows_from_image(struct em_rows *r, const struct em_image *img);

/* Defaults for the option structs above. */
void em_read_opts_init(struct em_read_opts *o);
void em_write_opts_init(struct em_write_opts *o);
/* Zeroes meta, exr_envmap = -1. */
void em_image_meta_init(struct em_image_meta *m);

/* ---- formats ---- */

/* Format from the first bytes (EXR 76 2f 31 01, PNG 89 50 4e 47, HDR
 * "#?", JPEG ff d8 ff, KTX2 and KTX their 12-byte identifiers, DDS
 * "DDS "), or EM_FORMAT_NONE. */
enum em_format em_io_sniff(const unsigned char *head, size_t len);
/* Format from a file name's extension (.exr .png .hdr .pic .rgbe .jpg
 * .jpeg .tga .ktx2 .ktx .dds, any case), or EM_FORMAT_NONE. */
enum em_format em_io_format_from_path(const char *path);
/* Format by name or extension ("exr", "HDR", "pic", "jpg"), or
 * EM_FORMAT_NONE. */
enum em_format em_io_format_parse(const char *name);
/* "exr", "png", "hdr", "jpeg", "tga", "ktx2", "ktx", "dds"; "none" for
 * anything else. */
const char *em_io_format_name(enum em_format f);
/* Whether envmap can write f (false for EM_FORMAT_NONE). */
bool em_io_format_can_write(enum em_format f);
/* Whether f's files can hold everything in caps (enum em_format_cap
 * bits); false for EM_FORMAT_NONE. */
bool em_io_format_can(enum em_format f, unsigned caps);
/* The formats' names joined with ", " as how (enum em_format_list bits)
 * says, into buf (n bytes, NUL-terminated, cut to fit): "exr, png, hdr",
 * ".exr, .png or .hdr", "exr, png, radiance hdr, jpeg or tga". Returns
 * the length of the whole list, as snprintf does. */
size_t em_io_format_list(char *buf, size_t n, unsigned how);

/* ---- files ----
 * d (may be NULL) receives the reason of a failure: file is the path as
 * given ("-" for stdin or stdout), text the phrase (or "" when there is
 * nothing beyond the code). errno holds the cause of an EM_ERR_IO. */

/* Loads path ("-" is stdin) in whatever format its bytes say. */
enum em_err em_io_load(const char *path, const struct em_read_opts *o,
		       struct em_image *img, struct em_image_meta *meta,
		       struct em_diag *d);
/* Saves atomically: a temporary file in path's directory, renamed over
 * path only on success, removed on failure ("-" writes to stdout; an
 * existing device or FIFO, such as /dev/null, is written in place; a
 * symbolic link is followed). *clamped (may be NULL) counts what the file
 * could not hold: for EXR half, the values clamped to +-65504; for PNG
 * with EM_TONEMAP_NONE, the texels with a colour channel clipped at 1;
 * else 0. */
enum em_err em_io_save(const char *path, enum em_format fmt,
		       const struct em_image *img, const struct em_write_opts *o,
		       long *clamped, struct em_diag *d);
enum em_err em_io_save_rows(const char *path, enum em_format fmt,
			    const struct em_rows *rows,
			    const struct em_write_opts *o, long *clamped,
			    struct em_diag *d);

/* A cube map and its mip chain, for the containers (KTX2, KTX, DDS).
 * Level k has faces of max(1, size >> k) texels a side; face[k][f] is its
 * face f (+X -X +Y -Y +Z -Z, envmap's orientation: docs/conventions.md)
 * as rows of RGBA float, top row first; every container stores them as
 * they are (see em_io_save_chain). Caller-owned; not kept. */
#define EM_CHAIN_MAX_LEVELS 16
struct em_cube_chain {
	int size, levels;
	const float *face[EM_CHAIN_MAX_LEVELS][6];
};

/* The face size of level `level` of a chain of level-0 face `size`:
 * max(1, size >> level); and how many levels a face of `size` has down
 * to 1x1 (floor(log2 size) + 1). The one rule of every chain. */
int em_chain_level_size(int size, int level);
int em_chain_max_levels(int64_t size);

/* Saves chain c atomically in fmt (a format with EM_FORMAT_CAP_CUBE_CHAIN;
 * EM_ERR_INVALID otherwise), as em_io_save does. o->exr_float picks 32-bit
 * float texels, else half (RGBA16F); half overflow is clamped to +-65504
 * and, when it happens, reported as a warning in d ("N values beyond the
 * half range clamped to 65504"). The faces go in as envmap keeps them:
 * every container's cube convention is envmap's face table
 * (docs/conventions.md section 3.1). o->writer names the program. */
enum em_err em_io_save_chain(const char *path, enum em_format fmt,
			     const struct em_cube_chain *c,
			     const struct em_write_opts *o, struct em_diag *d);

/* Staged saves, for a set of files that must change together (the six
 * faces): em_io_stage_rows writes path's temporary file completely, as
 * em_io_save_rows does, but keeps it; em_io_commit then renames every
 * staged file over its target (on a failure, *failed names that target
 * and the rest are removed), and em_io_discard removes them all. Up to
 * six at once. A device or FIFO target is written in place at once. */
enum em_err em_io_stage_rows(const char *path, enum em_format fmt,
			     const struct em_rows *rows,
			     const struct em_write_opts *o, long *clamped,
			     struct em_diag *d);
/* The error's file is the target that failed (also in *failed). */
enum em_err em_io_commit(const char **failed, struct em_diag *d);
void em_io_discard(void);

/* Removes the temporary files of the saves in progress (and finishes a
 * commit under way); async-signal-safe, for SIGINT / SIGTERM handlers. */
void em_io_cleanup(void);

#ifdef __cplusplus
}
#endif

#endif
