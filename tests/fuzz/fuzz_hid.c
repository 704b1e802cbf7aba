/* fuzz_hid.c - libFuzzer target for the HID report descriptor parser and
 * the report decoder (ingest/hid.c): the input is parsed as a report
 * descriptor, and every field of up to 32 bits of the layout it gives is
 * decoded from the input itself and from its tail, as reports; then the
 * input is parsed as a replay file, whose descriptor and reports go the
 * same way. */
#include <stddef.h>
#include <stdint.h>

#include "ingest/hid.h"

int	LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
decode_all(const struct tr_hid_layout *l, const unsigned char *rep,
    size_t len)
{
	struct tr_err err = TR_ERR_INIT;
	int64_t raw;
	double v;
	size_t i;

	for (i = 0; i < l->n_fields; i++) {
		if (l->fields[i].bit_size > 32)
			continue;
		(void)tr_hid_extract(&l->fields[i], rep, len, &raw, &err);
		(void)tr_hid_decode(&l->fields[i], rep, len, &v, &err);
		if (len > 1)
			(void)tr_hid_decode(&l->fields[i], rep + len / 2,
			    len - len / 2, &v, &err);
	}
}

static void
descriptor(const unsigned char *d, size_t n, const unsigned char *rep,
    size_t len)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_hid_layout l;
	struct tr_hid_field f;
	double v;

	if (tr_hid_parse("fuzz", d, n, &l, &err) != 0)
		return;
	decode_all(&l, rep, len);
	if (tr_hid_find_illuminance(&l, &f, &err) == 0)
		(void)tr_hid_decode(&f, rep, len, &v, &err);
	tr_hid_layout_release(&l);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct tr_err err = TR_ERR_INIT;
	struct tr_hid_replay r;
	size_t i;

	descriptor(data, size, data, size);
	if (tr_hid_replay_parse("fuzz", data, size, &r, &err) != 0)
		return 0;
	for (i = 0; i < r.n_reports; i++)
		descriptor(r.descriptor, r.descriptor_len,
		    r.data + r.report_off[i], r.report_len[i]);
	tr_hid_replay_release(&r);
	return 0;
}
