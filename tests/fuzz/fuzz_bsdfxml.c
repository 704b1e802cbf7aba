/* fuzz_bsdfxml.c - libFuzzer target for the BSDF XML reader, the whole
 * document kept (every band, Rows, tensor trees) and each tree looked up.
 * The first byte's two low bits pick the wavelength asked for: none
 * (the reader chooses: Visible, else Solar, else the first band), Visible
 * or Solar, so that every path is reached. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "num/bsdftree.h"
#include "ingest/ingest.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_gonio_set *sets = NULL;
	struct tr_bsdf_doc doc;
	struct tr_err err = TR_ERR_INIT;
	size_t n = 0, i, k;
	static const char *const wls[4] = { NULL, "Visible", "Solar",
	    "Visible" };
	const char *wl = size > 0 ? wls[data[0] & 3] : NULL;

	if (tr_ingest_bsdf_xml_doc("fuzz", data, size, wl, &sets, &n, &doc,
	    &err) == 0) {
		for (i = 0; i < doc.n_blocks; i++) {
			const struct tr_bsdf_block *b = &doc.blocks[i];
			void *t;

			if ((b->n > 0 && b->value[b->n - 1] < 0) ||
			    b->layer < 0 || b->direction == NULL)
				abort();
			if (b->tree == 0)
				continue;
			if ((t = tr_tree_open(b, &err)) == NULL)
				abort();	/* the reader checked it */
			if (tr_tree_eval(t, -0.3, 0.2, 0.5, -0.1) < 0)
				abort();
			tr_tree_close(t);
		}
		tr_bsdf_doc_release(&doc);
		/* Touch every value, so that a wrong size shows. */
		for (i = 0; i < n; i++)
			for (k = 0; k < sets[i].n_inc; k++)
				if (sets[i].inc[k].n == 0 ||
				    sets[i].inc[k].value[sets[i].inc[k].n - 1] < 0)
					abort();
		for (i = 0; i < n; i++)
			tr_gonio_set_release(&sets[i]);
		free(sets);
	} else if (sets != NULL || n != 0 || err.code == 0) {
		abort();
	}
	return 0;
}
