/* fuzz_bakemeta.c: the parser of a bake's record (the envmapBake text a
 * shard carries, bake.h's em_bake_meta) on arbitrary text: whatever it
 * accepts formats back to the same text and agrees with itself. */
#include <stdlib.h>
#include <string.h>

#include "envmap/bake.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *text = malloc(size + 1);
	if (!text)
		return 0;
	memcpy(text, data, size);
	text[size] = '\0'; /* an attribute is a C string: cut at the first NUL */
	static struct em_bake_meta m, again;
	if (em_bake_meta_parse(text, &m, NULL) == EM_OK) {
		char out[EM_BAKE_META_KEYS * (EM_BAKE_META_KEY + EM_BAKE_META_VALUE + 1)];
		size_t n = em_bake_meta_format(&m, out, sizeof out);
		if (n >= sizeof out || strcmp(out, text) != 0)
			__builtin_trap(); /* a round trip keeps the text */
		if (em_bake_meta_parse(out, &again, NULL) != EM_OK ||
		    em_bake_meta_mismatch(&m, &again))
			__builtin_trap();
		for (int i = 0; i < m.n; i++)
			if (!em_bake_meta_get(&m, m.kv[i].key))
				__builtin_trap();
	}
	free(text);
	return 0;
}
