/* io_exr.cpp: the only user of OpenEXR (C++ API; the 3.1.5 C core cannot
 * decode DWAA/DWAB).
 *
 * Reading: the header is read and checked (data window against the texel
 * cap, offset table against the file size) before InputFile allocates
 * anything; then the data window is decoded straight into the RGBA float
 * image through FLOAT slices. A FILE that cannot seek (a pipe) is read
 * into memory, lazily: a refused header costs only the header's bytes.
 *
 * Writing: scanline RGB(A), half (clamped to +-65504 in bounded row
 * chunks) or float; a FILE that cannot seek is written to memory first,
 * because OpenEXR seeks back to write the offset table.
 *
 * No exception crosses the C boundary. What needs no OpenEXR is apart:
 * the byte streams in exr_stream.cpp, the channel plan, the header checks
 * and the details in exr_plan.cpp; every OpenEXR call is here. */
#include <OpenEXRConfig.h>

/* OpenEXR 3.1.5 headers come in with -I, not -isystem: their own warnings
 * (ImfRational.h shadows) would fail -Werror. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfEnvmapAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfPartType.h>
#include <ImfRgbaFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>
#include <ImfTileDescription.h>
#include <ImfVersion.h>
#include <half.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

/* C headers: a C idiom like a function named after its struct
 * (em_image_stats) is a -Wshadow error in C++. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include "envmap/image.h"
#include "envmap/libs.h"
#include "format.h"
#pragma GCC diagnostic pop
#include "exr_plan.h"

/* OpenEXR's exception types for the library-free streams (exr_stream.h). */
void em_exr::throw_input(const char *what)
{
	throw Iex::InputExc(what);
}
void em_exr::throw_io(const char *what)
{
	throw Iex::IoExc(what);
}
void em_exr::throw_arg(const char *what)
{
	throw Iex::ArgExc(what);
}

extern "C" const char *em_exr_version(void)
{
	return OPENEXR_VERSION_STRING;
}

namespace {

/* the adapter's private names, io_exr.cpp's and the library-free files' */
using namespace em_exr;

const float HALF_MAX_F = 65504.0f;

/* ---- threads ---- */

/* OpenEXR's global pool, resized only when the request changes. Returns
 * the numThreads to pass to a file: 0 (decode in the caller) for one
 * thread. */
int use_threads(int requested)
{
	static std::mutex mu;
	static int current = -1;
	int pool = pool_size(requested, (long)std::thread::hardware_concurrency());
	std::lock_guard<std::mutex> lock(mu);
	if (current != pool) {
		Imf::setGlobalThreadCount(pool);
		current = pool;
	}
	return pool;
}

/* ---- streams ----
 * The FILE and memory streams are exr_stream.cpp's; these hand them to
 * OpenEXR. */

class ImfIn : public Imf::IStream {
public:
	explicit ImfIn(em_exr::In &in) : Imf::IStream(em_exr::STREAM_NAME), in_(in) {}
	bool read(char c[], int n) override { return in_.read(c, n); }
	uint64_t tellg() override { return in_.tellg(); }
	void seekg(uint64_t pos) override { in_.seekg(pos); }
	void clear() override { in_.clear(); }
	bool isMemoryMapped() const override { return in_.isMemoryMapped(); }
	char *readMemoryMapped(int n) override { return in_.readMemoryMapped(n); }

private:
	em_exr::In &in_;
};

class ImfOut : public Imf::OStream {
public:
	explicit ImfOut(em_exr::Out &out) : Imf::OStream(em_exr::STREAM_NAME), out_(out) {}
	void write(const char c[], int n) override { out_.write(c, n); }
	uint64_t tellp() override { return out_.tellp(); }
	void seekp(uint64_t pos) override { out_.seekp(pos); }

private:
	em_exr::Out &out_;
};

/* ---- header facts ---- */

const char *compression_name(Imf::Compression c)
{
	switch (c) {
	case Imf::NO_COMPRESSION: return "none";
	case Imf::RLE_COMPRESSION: return "rle";
	case Imf::ZIPS_COMPRESSION: return "zips";
	case Imf::ZIP_COMPRESSION: return "zip";
	case Imf::PIZ_COMPRESSION: return "piz";
	case Imf::PXR24_COMPRESSION: return "pxr24";
	case Imf::B44_COMPRESSION: return "b44";
	case Imf::B44A_COMPRESSION: return "b44a";
	case Imf::DWAA_COMPRESSION: return "dwaa";
	case Imf::DWAB_COMPRESSION: return "dwab";
	default: return "unknown";
	}
}

int lines_per_chunk(Imf::Compression c)
{
	switch (c) {
	case Imf::ZIP_COMPRESSION:
	case Imf::PXR24_COMPRESSION: return 16;
	case Imf::PIZ_COMPRESSION:
	case Imf::B44_COMPRESSION:
	case Imf::B44A_COMPRESSION:
	case Imf::DWAA_COMPRESSION: return 32;
	case Imf::DWAB_COMPRESSION: return 256;
	default: return 1;
	}
}

const char *pixel_type_name(Imf::PixelType t)
{
	switch (t) {
	case Imf::HALF: return "half";
	case Imf::FLOAT: return "float";
	case Imf::UINT: return "uint";
	default: return "unknown";
	}
}

/* Luminance/chroma (Y, RY, BY; half): RgbaInputFile reconstructs RGB,
 * 64 rows at a time through a half scratch buffer. */
void read_yc(Imf::IStream &is, int threads, const IMATH_NAMESPACE::Box2i &dw,
	     struct em_image *img)
{
	Imf::RgbaInputFile in(is, threads);
	const int w = img->width, h = img->height, rows = std::min(64, h);
	std::vector<Imf::Rgba> scratch((size_t)rows * (size_t)w);
	for (int r0 = 0; r0 < h; r0 += rows) {
		int nrows = std::min(rows, h - r0);
		/* texel (x, y) of the file at base[x + y * w]: the base is
		 * scratch - (min.x + (min.y + r0) * w) texels, in wrapping
		 * integer arithmetic, never a pointer out of bounds */
		int64_t off = (int64_t)dw.min.x + ((int64_t)dw.min.y + r0) * w;
		uintptr_t base = (uintptr_t)scratch.data() -
			(uintptr_t)off * (uintptr_t)sizeof(Imf::Rgba);
		in.setFrameBuffer((Imf::Rgba *)base, 1, (size_t)w);
		in.readPixels(dw.min.y + r0, dw.min.y + r0 + nrows - 1);
		for (int y = 0; y < nrows; y++) {
			float *p = em_image_at(img, 0, r0 + y);
			const Imf::Rgba *q = &scratch[(size_t)y * (size_t)w];
			for (int x = 0; x < w; x++, p += 4, q++) {
				p[0] = q->r;
				p[1] = q->g;
				p[2] = q->b;
				p[3] = q->a;
			}
		}
	}
}

/* Levels as exr_plan.h names them. */
Levels levels_of(Imf::LevelMode m)
{
	switch (m) {
	case Imf::ONE_LEVEL: return Levels::ONE;
	case Imf::MIPMAP_LEVELS: return Levels::MIPMAP;
	case Imf::RIPMAP_LEVELS: return Levels::RIPMAP;
	default: return Levels::OTHER;
	}
}

void read_image(In &raw, MemIn *mem, int64_t file_size,
		const struct em_read_opts *o, int threads, struct em_image *img,
		struct em_image_meta *meta, char *d, size_t n)
{
	ImfIn is(raw);
	auto have = [&](uint64_t end) {
		if (mem)
			return mem->have(end);
		return file_size < 0 || end <= (uint64_t)file_size;
	};
	if (!have(1))
		refuse(EM_ERR_FORMAT, d, n, "empty file");
	if (!have(8))
		refuse(EM_ERR_FORMAT, d, n, "not an openexr file (%s)", "too short");

	/* magic and version, then the first header alone */
	char head[8];
	is.read(head, 8);
	if (!Imf::isImfMagic(head))
		refuse(EM_ERR_FORMAT, d, n, "not an openexr file");
	int version = (int)((uint32_t)(unsigned char)head[4] |
			    (uint32_t)(unsigned char)head[5] << 8 |
			    (uint32_t)(unsigned char)head[6] << 16 |
			    (uint32_t)(unsigned char)head[7] << 24);
	if (Imf::getVersion(version) != Imf::EXR_VERSION)
		refuse(EM_ERR_FORMAT, d, n, "unsupported openexr version %d",
		       Imf::getVersion(version));
	if (!Imf::supportsFlags(Imf::getFlags(version)))
		refuse(EM_ERR_FORMAT, d, n, "unsupported openexr flags 0x%x",
		       (unsigned)Imf::getFlags(version));
	if (Imf::isNonImage(version))
		refuse(EM_ERR_FORMAT, d, n, "deep images are not supported");

	try {
		prescan_headers(raw, Imf::isMultiPart(version), have, d, n);
	} catch (const Iex::InputExc &) {
		refuse(EM_ERR_FORMAT, d, n, "truncated header");
	}
	is.seekg(8);
	Imf::Header hdr;
	hdr.readFrom(is, version);
	const IMATH_NAMESPACE::Box2i dw = hdr.dataWindow();
	int64_t w, h, cap = em_read_opts_cap(o);
	check_window(dw.min.x, dw.min.y, dw.max.x, dw.max.y, cap, &w, &h, d, n);

	/* a single part says so in the version field, a part in its type */
	const bool multipart = Imf::isMultiPart(version);
	const bool tiled = multipart ? hdr.hasType() && Imf::isTiled(hdr.type())
				     : Imf::isTiled(version);
	hdr.sanityCheck(tiled, multipart);
	std::vector<ChannelInfo> chans;
	for (Imf::ChannelList::ConstIterator it = hdr.channels().begin();
	     it != hdr.channels().end(); ++it)
		chans.push_back({it.name(), it.channel().xSampling, it.channel().ySampling,
				 pixel_type_name(it.channel().type)});
	Plan plan = plan_channels(chans, d, n);

	uint64_t header_end = is.tellg();
	if (mem) {
		mem->complete();
		file_size = (int64_t)mem->size();
	}
	Chunking ck = {tiled, lines_per_chunk(hdr.compression()), 0, 0, Levels::ONE, false};
	if (tiled) {
		const Imf::TileDescription &td = hdr.tileDescription();
		ck.tile_x = td.xSize;
		ck.tile_y = td.ySize;
		ck.levels = levels_of(td.mode);
		ck.round_up = td.roundingMode == Imf::ROUND_UP;
	}
	check_chunks(ck, w, h, file_size, header_end, d, n);

	if (meta) {
		meta->format = EM_FORMAT_EXR;
		meta->channels = plan.channels;
		em_meta_set(meta->pixel_type, sizeof meta->pixel_type,
			    plan.pixel_type.c_str());
		em_meta_set(meta->compression, sizeof meta->compression,
			    compression_name(hdr.compression()));
		meta->tiled = tiled;
		const Imf::StringAttribute *lay =
			hdr.findTypedAttribute<Imf::StringAttribute>("envmapLayout");
		em_meta_set(meta->layout, sizeof meta->layout,
			    lay ? lay->value().c_str() : "");
		const Imf::StringAttribute *bake =
			hdr.findTypedAttribute<Imf::StringAttribute>("envmapBake");
		em_meta_set(meta->bake, sizeof meta->bake, bake ? bake->value().c_str() : "");
		meta->exr_envmap = -1;
		if (Imf::hasEnvmap(hdr)) {
			int e = (int)Imf::envmap(hdr);
			if (e == Imf::ENVMAP_LATLONG || e == Imf::ENVMAP_CUBE)
				meta->exr_envmap = e;
		}
	}

	enum em_err e = em_image_init(img, (int)w, (int)h, cap);
	if (e != EM_OK)
		refuse(e, d, n, e == EM_ERR_NOMEM ? "out of memory for %lldx%lld texels"
		       : "image %lldx%lld refused", (long long)w, (long long)h);

	is.seekg(0);
	is.clear();
	if (plan.mode == Mode::YC) {
		read_yc(is, threads, dw, img);
		return;
	}
	Imf::InputFile in(is, threads);
	const IMATH_NAMESPACE::Box2i &idw = in.header().dataWindow();
	if (idw != dw)
		refuse(EM_ERR_FORMAT, d, n, "inconsistent header");
	Imf::FrameBuffer fb;
	const size_t xs = 4 * sizeof(float), ys = xs * (size_t)w;
	/* a slice for a channel the file lacks reads as its fillValue: alpha
	 * 1 (unless a lone A is the grey channel: then set below) */
	const bool fill_alpha = plan.names[3].empty() && plan.names[0] != "A";
	for (int i = 0; i < 4; i++) {
		if (plan.names[i].empty() && !(i == 3 && fill_alpha))
			continue;
		/* Make offsets the base by -min in 64 bits; the pointer given
		 * is the texel at the data window's min corner */
		Imf::Slice s = Imf::Slice::Make(Imf::FLOAT, img->px + i, dw, xs, ys,
						1, 1, i == 3 ? 1.0 : 0.0);
		fb.insert(plan.names[i].empty() ? "A" : plan.names[i], s);
	}
	in.setFrameBuffer(fb);
	in.readPixels(dw.min.y, dw.max.y);

	if (plan.mode == Mode::GREY)
		spread_grey(img->px, (size_t)w * (size_t)h, !plan.names[3].empty());
}

} // namespace

extern "C" enum em_err em_exr_read(FILE *f, const struct em_read_opts *o,
				   struct em_image *img, struct em_image_meta *meta,
				   char *detail, size_t detail_len)
{
	if (detail && detail_len)
		detail[0] = '\0';
	if (img) {
		img->width = img->height = 0;
		img->px = nullptr;
	}
	if (meta)
		em_image_meta_init(meta);
	if (!f || !img) {
		em_detail(detail, detail_len, "no file or image");
		return EM_ERR_INVALID;
	}

	std::unique_ptr<FileIn> file;
	std::unique_ptr<MemIn> mem;
	int64_t file_size = -1;
	enum em_err rc = EM_OK;
	try {
		int threads = use_threads(o ? o->threads : 0);
		/* a pipe: up to a float RGBA image of the cap, plus room */
		uint64_t mem_cap = (uint64_t)em_read_opts_cap(o) * 16u + (64u << 20);
		int err = open_in(f, mem_cap, file, mem, file_size);
		if (err) {
			put_errno_detail(detail, detail_len, err);
			errno = err;
			return EM_ERR_IO;
		}
		In &raw = file ? (In &)*file : (In &)*mem;
		read_image(raw, mem.get(), file_size, o, threads, img, meta, detail,
			   detail_len);
		return EM_OK;
	} catch (const ReadError &r) {
		rc = r.code;
	} catch (...) {
		rc = caught_detail(detail, detail_len);
	}
	int err = 0;
	rc = stream_findings(rc, file.get(), mem.get(), &err, detail, detail_len);
	em_image_release(img);
	if (meta)
		em_image_meta_init(meta);
	sanitize_detail(detail, detail_len);
	if (rc == EM_ERR_IO)
		errno = err;
	return rc;
}

namespace {

/* c is the enum's bits as an int: a C caller may pass any int, and a
 * value outside the enum's range is undefined to load as the C++ enum. */
bool map_compression(long c, Imf::Compression *out)
{
	switch (c) {
	case EM_EXR_DEFAULT:
	case EM_EXR_ZIP: *out = Imf::ZIP_COMPRESSION; return true;
	case EM_EXR_NONE: *out = Imf::NO_COMPRESSION; return true;
	case EM_EXR_RLE: *out = Imf::RLE_COMPRESSION; return true;
	case EM_EXR_ZIPS: *out = Imf::ZIPS_COMPRESSION; return true;
	case EM_EXR_PIZ: *out = Imf::PIZ_COMPRESSION; return true;
	case EM_EXR_PXR24: *out = Imf::PXR24_COMPRESSION; return true;
	case EM_EXR_B44: *out = Imf::B44_COMPRESSION; return true;
	case EM_EXR_B44A: *out = Imf::B44A_COMPRESSION; return true;
	case EM_EXR_DWAA: *out = Imf::DWAA_COMPRESSION; return true;
	case EM_EXR_DWAB: *out = Imf::DWAB_COMPRESSION; return true;
	}
	return false;
}

const char *const RGBA_NAMES[4] = {"R", "G", "B", "A"};

void write_image(Out &raw, const struct em_rows *img, bool alpha,
		 bool as_float, Imf::Compression comp, const char *layout,
		 const char *bake, int envmap, int threads, long *clamped)
{
	const int w = img->width, h = img->height, nch = alpha ? 4 : 3;
	Imf::Header hdr(w, h);
	hdr.compression() = comp;
	Imf::PixelType type = as_float ? Imf::FLOAT : Imf::HALF;
	for (int c = 0; c < nch; c++)
		hdr.channels().insert(RGBA_NAMES[c], Imf::Channel(type));
	if (layout)
		hdr.insert("envmapLayout", Imf::StringAttribute(layout));
	if (bake)
		hdr.insert("envmapBake", Imf::StringAttribute(bake));
	if (envmap == Imf::ENVMAP_LATLONG || envmap == Imf::ENVMAP_CUBE)
		Imf::addEnvmap(hdr, (Imf::Envmap)envmap);

	ImfOut os(raw); /* outlives out, whose destructor writes through it */
	Imf::OutputFile out(os, hdr, threads);
	/* a band of rows at a time (plus their half copy) */
	const int64_t rows = band_rows(lines_per_chunk(comp), threads, w, h);
	std::vector<float> band((size_t)(rows * w * 4));
	std::vector<half> scratch(as_float ? 0 : (size_t)(rows * w * nch));
	const size_t hxs = (size_t)nch * sizeof(half), hys = hxs * (size_t)w;
	const size_t fxs = 4 * sizeof(float), fys = fxs * (size_t)w;
	long count = 0;
	for (int y0 = 0; y0 < h; y0 += (int)rows) {
		int nrows = (int)std::min<int64_t>(rows, h - y0);
		const float *src = get_rows(img, y0, nrows, band.data());
		Imf::FrameBuffer fb;
		if (as_float) {
			/* straight from the rows: no conversion */
			for (int c = 0; c < nch; c++)
				fb.insert(RGBA_NAMES[c],
					  Imf::Slice::Make(Imf::FLOAT, src + c,
							   IMATH_NAMESPACE::V2i(0, y0), w,
							   nrows, fxs, fys));
		} else {
			half *dst = scratch.data();
			for (int64_t i = 0; i < (int64_t)nrows * w; i++, src += 4)
				for (int c = 0; c < nch; c++) {
					float v = src[c];
					if (std::fabs(v) > HALF_MAX_F && std::isfinite(v)) {
						v = v > 0 ? HALF_MAX_F : -HALF_MAX_F;
						count++;
					}
					*dst++ = half(v);
				}
			for (int c = 0; c < nch; c++)
				fb.insert(RGBA_NAMES[c],
					  Imf::Slice::Make(Imf::HALF, scratch.data() + c,
							   IMATH_NAMESPACE::V2i(0, y0), w,
							   nrows, hxs, hys));
		}
		out.setFrameBuffer(fb);
		out.writePixels(nrows);
	}
	if (clamped)
		*clamped = count;
}

} // namespace

extern "C" enum em_err em_exr_write_rows(FILE *f, const struct em_rows *img,
					 const struct em_write_opts *o, long *clamped,
					 char *detail, size_t detail_len)
{
	if (detail && detail_len)
		detail[0] = '\0';
	if (clamped)
		*clamped = 0;
	if (!f || !img || !img->get ||
	    em_image_check_size(img->width, img->height, 0) != EM_OK) {
		em_detail(detail, detail_len, "no image to write");
		return EM_ERR_INVALID;
	}
	bool alpha = o && o->alpha, as_float = o && o->exr_float;
	Imf::Compression comp;
	std::underlying_type<enum em_exr_compression>::type craw = EM_EXR_DEFAULT;
	if (o)
		memcpy(&craw, &o->exr_compression, sizeof craw);
	if (!map_compression((long)craw, &comp)) {
		em_detail(detail, detail_len, "unknown compression %ld", (long)craw);
		return EM_ERR_INVALID;
	}
	const char *layout = o ? o->layout : nullptr, *bake = o ? o->bake : nullptr;
	int envmap = o ? o->exr_envmap : -1;

	std::unique_ptr<FileOut> file;
	std::unique_ptr<MemOut> mem;
	enum em_err rc = EM_OK;
	int err = 0;
	try {
		int threads = use_threads(o ? o->threads : 0);
		open_out(f, file, mem);
		Out &raw = file ? (Out &)*file : (Out &)*mem;
		/* OutputFile's destructor writes the offset table and swallows
		 * its errors: the stream's record tells */
		write_image(raw, img, alpha, as_float, comp, layout, bake, envmap, threads,
			    clamped);
		if (file && file->error())
			err = file->error();
		if (mem && !err)
			err = mem->copy_to(f);
		if (!err)
			return EM_OK;
		rc = EM_ERR_IO;
	} catch (const RowsError &re) {
		rc = re.code;
		em_detail(detail, detail_len, "%s", em_err_str(re.code));
	} catch (...) {
		rc = caught_detail(detail, detail_len);
	}
	if (!err && file)
		err = file->error();
	if (err) {
		rc = EM_ERR_IO;
		put_errno_detail(detail, detail_len, err);
	}
	if (clamped && rc != EM_OK)
		*clamped = 0;
	sanitize_detail(detail, detail_len);
	if (rc == EM_ERR_IO)
		errno = err;
	return rc;
}

namespace {

bool exr_sniff(const unsigned char *h, size_t len)
{
	return len >= 4 && h[0] == 0x76 && h[1] == 0x2f && h[2] == 0x31 && h[3] == 0x01;
}

const char *const exr_ext[] = { "exr", nullptr };

} // namespace

/* in order: id, name, title, ext, sniff, read, write_rows, caps, write_chain */
extern "C" const struct em_format_row em_format_exr = {
	EM_FORMAT_EXR, "exr", "exr", exr_ext, exr_sniff, em_exr_read, em_exr_write_rows,
	EM_FORMAT_CAP_FLOAT | EM_FORMAT_CAP_ALPHA | EM_FORMAT_CAP_LAYOUT |
		EM_FORMAT_CAP_EXR_ENVMAP,
	nullptr,
};
