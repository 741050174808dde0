/* bake_meta.c: the record of a bake (bake.h's em_bake_meta): its
 * "key=value" words, and the baker's part of it, with a hash of what the
 * scene resolved to (so that shards baked on machines with the scene at
 * other paths still match, and an edited texture does not). */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "bake_impl.h"

void em_bake_meta_init(struct em_bake_meta *m)
{
	memset(m, 0, sizeof *m);
}

static bool key_char(char c)
{
	return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-';
}

static bool value_char(char c)
{
	return c > ' ' && c < 127;
}

static int find(const struct em_bake_meta *m, const char *key)
{
	for (int i = 0; i < m->n; i++)
		if (strcmp(m->kv[i].key, key) == 0)
			return i;
	return -1;
}

const char *em_bake_meta_get(const struct em_bake_meta *m, const char *key)
{
	int i = find(m, key);
	return i < 0 ? NULL : m->kv[i].value;
}

enum em_err em_bake_meta_parse(const char *text, struct em_bake_meta *m,
			       struct em_diag *d)
{
	em_bake_meta_init(m);
	const char *p = text;
	for (int w = 1; *p; w++) {
		const char *k = p;
		while (key_char(*p))
			p++;
		size_t kn = (size_t)(p - k);
		if (*p != '=' || kn == 0)
			return em_diag_fail(d, EM_ERR_FORMAT, NULL, 0, "word %d: %s", w,
					    kn ? "no '='" : "no key");
		const char *v = ++p;
		while (value_char(*p))
			p++;
		size_t vn = (size_t)(p - v);
		if (vn == 0 || (*p && *p != ' ') || (*p == ' ' && !p[1]))
			return em_diag_fail(d, EM_ERR_FORMAT, NULL, 0, "word %d: %s", w,
					    vn ? "bad character" : "no value");
		if (kn >= EM_BAKE_META_KEY || vn >= EM_BAKE_META_VALUE)
			return em_diag_fail(d, EM_ERR_FORMAT, NULL, 0, "word %d: too long", w);
		if (m->n == EM_BAKE_META_KEYS)
			return em_diag_fail(d, EM_ERR_FORMAT, NULL, 0, "more than %d words",
					    EM_BAKE_META_KEYS);
		char key[EM_BAKE_META_KEY];
		memcpy(key, k, kn);
		key[kn] = '\0';
		if (find(m, key) >= 0)
			return em_diag_fail(d, EM_ERR_FORMAT, NULL, 0, "word %d: '%s' twice",
					    w, key);
		memcpy(m->kv[m->n].key, key, kn + 1);
		memcpy(m->kv[m->n].value, v, vn);
		m->kv[m->n++].value[vn] = '\0';
		if (*p == ' ')
			p++;
	}
	return EM_OK;
}

enum em_err em_bake_meta_set(struct em_bake_meta *m, const char *key,
			     const char *fmt, ...)
{
	char v[EM_BAKE_META_VALUE];
	va_list ap;
	va_start(ap, fmt);
	int len = vsnprintf(v, sizeof v, fmt, ap);
	va_end(ap);
	size_t kn = strlen(key);
	if (len <= 0 || (size_t)len >= sizeof v || kn == 0 || kn >= EM_BAKE_META_KEY)
		return EM_ERR_RANGE;
	int i = find(m, key);
	if (i < 0) {
		if (m->n == EM_BAKE_META_KEYS)
			return EM_ERR_RANGE;
		i = m->n++;
		memcpy(m->kv[i].key, key, kn + 1);
	}
	memcpy(m->kv[i].value, v, (size_t)len + 1);
	return EM_OK;
}

size_t em_bake_meta_format(const struct em_bake_meta *m, char *buf, size_t n)
{
	size_t len = 0;
	if (n)
		buf[0] = '\0';
	for (int i = 0; i < m->n; i++) {
		int w = snprintf(len < n ? buf + len : NULL, len < n ? n - len : 0, "%s%s=%s",
				 i ? " " : "", m->kv[i].key, m->kv[i].value);
		len += w > 0 ? (size_t)w : 0;
	}
	return len;
}

static bool kept_apart(const char *key)
{
	return strcmp(key, "shard") == 0 || strcmp(key, "samples") == 0;
}

const char *em_bake_meta_mismatch(const struct em_bake_meta *a,
				  const struct em_bake_meta *b)
{
	for (int pass = 0; pass < 2; pass++) {
		const struct em_bake_meta *x = pass ? b : a, *y = pass ? a : b;
		for (int i = 0; i < x->n; i++) {
			const char *k = x->kv[i].key, *v = em_bake_meta_get(y, k);
			if (!kept_apart(k) && (!v || strcmp(v, x->kv[i].value) != 0))
				return k;
		}
	}
	return NULL;
}

/* ---- the baker's part ---- */

/* FNV-1a, 64 bits, continued from h. */
static uint64_t hash(uint64_t h, const void *p, size_t n)
{
	const unsigned char *c = p;
	for (size_t i = 0; i < n; i++)
		h = (h ^ c[i]) * 0x100000001b3u;
	return h;
}

#define HASH_START 0xcbf29ce484222325u

static uint64_t hash_image(uint64_t h, const struct em_image *img)
{
	h = hash(h, &img->width, sizeof img->width);
	h = hash(h, &img->height, sizeof img->height);
	return hash(h, img->px, 4 * sizeof(float) * (size_t)img->width * (size_t)img->height);
}

static uint64_t scene_hash(const struct em_bake *b)
{
	const struct em_mesh *m = b->m;
	uint64_t h = HASH_START;
	h = hash(h, m->pos, 3 * sizeof(float) * m->nverts);
	h = hash(h, m->tri, 3 * sizeof(uint32_t) * m->ntris);
	h = hash(h, m->tri_mat, sizeof(int32_t) * m->ntris);
	if (m->tri_uv) {
		h = hash(h, m->uv, 2 * sizeof(float) * m->nuv);
		h = hash(h, m->tri_uv, 3 * sizeof(uint32_t) * m->ntris);
	}
	if (m->tri_nrm) {
		h = hash(h, m->nrm, 3 * sizeof(float) * m->nnrm);
		h = hash(h, m->tri_nrm, 3 * sizeof(uint32_t) * m->ntris);
	}
	for (size_t i = 0; i < m->nmats; i++) {
		const struct em_material *mat = m->mats + i;
		h = hash(h, mat->kd, sizeof mat->kd);
		h = hash(h, mat->ke, sizeof mat->ke);
		h = hash(h, mat->ks, sizeof mat->ks);
		h = hash(h, &mat->illum, sizeof mat->illum);
		const struct tex *t[2] = { b->kd_tex[i], b->ke_tex[i] };
		for (int k = 0; k < 2; k++)
			h = t[k] ? hash_image(h, &t[k]->img) : hash(h, "-", 1);
	}
	return h;
}

enum em_err em_bake_describe(const struct em_bake *b, struct em_bake_meta *m)
{
	const struct em_bake_opts *o = &b->o;
	enum em_err e = em_bake_meta_set(m, "scene", "%016llx",
					 (unsigned long long)scene_hash(b));
	if (e == EM_OK)
		e = em_bake_meta_set(m, "origin", "%.17g,%.17g,%.17g", o->origin.x,
				     o->origin.y, o->origin.z);
	if (e == EM_OK)
		e = em_bake_meta_set(m, "seed", "%llu", (unsigned long long)o->seed);
	if (e == EM_OK)
		e = em_bake_meta_set(m, "shade", "%s", em_shade_name(o->shade));
	if (e == EM_OK)
		e = em_bake_meta_set(m, "max-bounces", "%d", o->max_bounces);
	if (e == EM_OK)
		e = em_bake_meta_set(m, "rr-depth", "%d", o->rr_depth);
	if (e == EM_OK && o->bg_map) {
		const struct em_layout_geom *g = em_sampler_geom(o->bg_map);
		uint64_t h = hash(HASH_START, &g->layout, sizeof g->layout);
		e = em_bake_meta_set(m, "background", "map-%016llx",
				     (unsigned long long)hash_image(h, em_sampler_image(o->bg_map)));
	} else if (e == EM_OK) {
		e = em_bake_meta_set(m, "background", "%.9g,%.9g,%.9g",
				     (double)o->background[0], (double)o->background[1],
				     (double)o->background[2]);
	}
	return e;
}
