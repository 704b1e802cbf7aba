/* test_hid.c - the HID report descriptor parser and report decoder
 * (ingest/hid.c) on two ambient light sensor descriptors laid out
 * differently, malformed descriptors, the capture arithmetic and replay
 * files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/buf.h"
#include "common/model.h"
#include "ingest/hid.h"
#include "ingest/ingest.h"
#include "tests/unit/test.h"

/* The Ambient Light Sensor example report descriptor of the HID Sensor
 * Usage Tables (HUTRR39, 2011: the example descriptors section, "Ambient
 * Light Sensor"), transcribed with each of the document's macros expanded
 * to the bytes the document defines for it.  One physical collection, no
 * report id.  Features: connection type, reporting state, power state,
 * sensor state, report interval, and the illuminance's change
 * sensitivity (modifier 0xE), maximum (0x2) and minimum (0x3).  Input:
 * sensor state (8 bits), sensor event (8 bits), illuminance (16 bits,
 * logical 0..0xFFFF, lux, unit exponent 0x0F: one digit past the
 * point), colour temperature (16 bits, kelvin), chromaticity x and y (16
 * bits each, exponent 0x0C). */
static const unsigned char spec_als[] = {
	0x05, 0x20,			/* HID_USAGE_PAGE_SENSOR */
	0x09, 0x41,			/* ..._TYPE_LIGHT_AMBIENTLIGHT */
	0xA1, 0x00,			/* HID_COLLECTION(Physical) */
	/* feature reports */
	0x05, 0x20,			/* HID_USAGE_PAGE_SENSOR */
	0x0A, 0x09, 0x03,		/* ..._PROPERTY_SENSOR_CONNECTION_TYPE */
	0x15, 0x00,			/* HID_LOGICAL_MIN_8(0) */
	0x25, 0x02,			/* HID_LOGICAL_MAX_8(2) */
	0x75, 0x08,			/* HID_REPORT_SIZE(8) */
	0x95, 0x01,			/* HID_REPORT_COUNT(1) */
	0xA1, 0x02,			/* HID_COLLECTION(Logical) */
	0x0A, 0x30, 0x08,		/* ..._CONNECTION_TYPE_PC_INTEGRATED_SEL */
	0x0A, 0x31, 0x08,		/* ..._PC_ATTACHED_SEL */
	0x0A, 0x32, 0x08,		/* ..._PC_EXTERNAL_SEL */
	0xB1, 0x00,			/* HID_FEATURE(Data_Arr_Abs) */
	0xC0,				/* HID_END_COLLECTION */
	0x0A, 0x16, 0x03,		/* ..._PROPERTY_REPORTING_STATE */
	0x15, 0x00, 0x25, 0x05, 0x75, 0x08, 0x95, 0x01,
	0xA1, 0x02,
	0x0A, 0x40, 0x08, 0x0A, 0x41, 0x08, 0x0A, 0x42, 0x08,	/* ..._SEL */
	0x0A, 0x43, 0x08, 0x0A, 0x44, 0x08, 0x0A, 0x45, 0x08,
	0xB1, 0x00, 0xC0,
	0x0A, 0x19, 0x03,		/* ..._PROPERTY_POWER_STATE */
	0x15, 0x00, 0x25, 0x05, 0x75, 0x08, 0x95, 0x01,
	0xA1, 0x02,
	0x0A, 0x50, 0x08, 0x0A, 0x51, 0x08, 0x0A, 0x52, 0x08,
	0x0A, 0x53, 0x08, 0x0A, 0x54, 0x08, 0x0A, 0x55, 0x08,
	0xB1, 0x00, 0xC0,
	0x0A, 0x01, 0x02,		/* HID_USAGE_SENSOR_STATE */
	0x15, 0x00, 0x25, 0x06, 0x75, 0x08, 0x95, 0x01,
	0xA1, 0x02,
	0x0A, 0x00, 0x08, 0x0A, 0x01, 0x08, 0x0A, 0x02, 0x08, 0x0A, 0x03,
	0x08, 0x0A, 0x04, 0x08, 0x0A, 0x05, 0x08, 0x0A, 0x06, 0x08,
	0xB1, 0x00, 0xC0,
	0x0A, 0x0E, 0x03,		/* ..._PROPERTY_REPORT_INTERVAL */
	0x15, 0x00,
	0x27, 0xFF, 0xFF, 0xFF, 0xFF,	/* HID_LOGICAL_MAX_32(0xFF,...) */
	0x75, 0x20, 0x95, 0x01,
	0x55, 0x00,			/* HID_UNIT_EXPONENT(0) */
	0xB1, 0x02,			/* HID_FEATURE(Data_Var_Abs) */
	0x0A, 0xD1, 0xE4,		/* HID_USAGE_SENSOR_DATA(ILLUMINANCE,
					 *   CHANGE_SENSITIVITY_REL_PCT) */
	0x15, 0x00,
	0x26, 0x10, 0x27,		/* HID_LOGICAL_MAX_16(0x10,0x27) */
	0x75, 0x10, 0x95, 0x01,
	0x55, 0x0E,			/* HID_UNIT_EXPONENT(0x0E) */
	0xB1, 0x02,
	0x0A, 0xD1, 0x24,		/* ...(ILLUMINANCE, MAX) */
	0x15, 0x00,
	0x26, 0xFF, 0xFF,		/* HID_LOGICAL_MAX_16(0xFF,0xFF) */
	0x75, 0x10, 0x95, 0x01,
	0x55, 0x0F,
	0xB1, 0x02,
	0x0A, 0xD1, 0x34,		/* ...(ILLUMINANCE, MIN) */
	0x15, 0x00, 0x26, 0xFF, 0xFF, 0x75, 0x10, 0x95, 0x01,
	0x55, 0x0F,
	0xB1, 0x02,
	/* input reports */
	0x05, 0x20,
	0x0A, 0x01, 0x02,		/* HID_USAGE_SENSOR_STATE */
	0x15, 0x00, 0x25, 0x06, 0x75, 0x08, 0x95, 0x01,
	0xA1, 0x02,
	0x0A, 0x00, 0x08, 0x0A, 0x01, 0x08, 0x0A, 0x02, 0x08, 0x0A, 0x03,
	0x08, 0x0A, 0x04, 0x08, 0x0A, 0x05, 0x08, 0x0A, 0x06, 0x08,
	0x81, 0x01,			/* HID_INPUT(Const_Arr_Abs) */
	0xC0,
	0x0A, 0x02, 0x02,		/* HID_USAGE_SENSOR_EVENT */
	0x15, 0x00, 0x25, 0x10, 0x75, 0x08, 0x95, 0x01,
	0xA1, 0x02,
	0x0A, 0x10, 0x08, 0x0A, 0x11, 0x08, 0x0A, 0x12, 0x08,	/* events */
	0x0A, 0x13, 0x08, 0x0A, 0x14, 0x08, 0x0A, 0x15, 0x08,
	0x0A, 0x16, 0x08, 0x0A, 0x17, 0x08, 0x0A, 0x18, 0x08,
	0x0A, 0x19, 0x08, 0x0A, 0x1A, 0x08, 0x0A, 0x1B, 0x08,
	0x0A, 0x1C, 0x08, 0x0A, 0x1D, 0x08, 0x0A, 0x1E, 0x08,
	0x0A, 0x1F, 0x08, 0x0A, 0x20, 0x08,
	0x81, 0x01,			/* HID_INPUT(Const_Arr_Abs) */
	0xC0,
	0x0A, 0xD1, 0x04,		/* ..._DATA_LIGHT_ILLUMINANCE */
	0x15, 0x00,			/* HID_LOGICAL_MIN_8(0) */
	0x26, 0xFF, 0xFF,		/* HID_LOGICAL_MAX_16(0xFF,0xFF) */
	0x67, 0xE1, 0x00, 0x00, 0x01,	/* HID_USAGE_SENSOR_UNITS_LUX */
	0x55, 0x0F,			/* HID_UNIT_EXPONENT(0x0F) */
	0x75, 0x10,			/* HID_REPORT_SIZE(16) */
	0x95, 0x01,			/* HID_REPORT_COUNT(1) */
	0x81, 0x03,			/* HID_INPUT(Const_Var_Abs) */
	0x0A, 0xD2, 0x04,		/* ..._DATA_LIGHT_COLOR_TEMPERATURE */
	0x15, 0x00, 0x26, 0xFF, 0xFF,
	0x67, 0x01, 0x00, 0x01, 0x00,	/* HID_USAGE_SENSOR_UNITS_KELVIN */
	0x55, 0x00,
	0x75, 0x10, 0x95, 0x01,
	0x81, 0x03,
	0x0A, 0xD4, 0x04,		/* ..._DATA_LIGHT_CHROMATICITY_X */
	0x15, 0x00, 0x26, 0xFF, 0xFF,
	0x65, 0x00,			/* HID_USAGE_SENSOR_UNITS_NOT_SPECIFIED */
	0x55, 0x0C,			/* HID_UNIT_EXPONENT(0x0C) */
	0x75, 0x10, 0x95, 0x01,
	0x81, 0x03,
	0x0A, 0xD5, 0x04,		/* ..._DATA_LIGHT_CHROMATICITY_Y */
	0x15, 0x00, 0x26, 0xFF, 0xFF,
	0x65, 0x00, 0x55, 0x0C,
	0x75, 0x10, 0x95, 0x01,
	0x81, 0x03,
	0xC0				/* HID_END_COLLECTION */
};

/* A second ambient light sensor, laid out the way many USB light meters
 * are, written for these tests (not taken from a device): one top-level
 * application collection per sensor, each with its own report id.  The
 * light sensor (report id 3) has features (reporting state, report
 * interval in ms), then inputs: two 12-bit vendor channels (page 0xFF00,
 * between Push and Pop), a pad byte, then the illuminance (16 bits at
 * bit 32, logical 0..50000 written as 0xC350 in two bytes, lux, unit
 * exponent -2 written as the whole byte 0xFE), then a long item.  A
 * human presence sensor (usage 0x11, report id 4) follows.  The same
 * bytes are the descriptor of tests/fixtures/hid/als-session.txt. */
static const unsigned char modelled_als[] = {
	0x05, 0x20, 0x09, 0x41, 0xA1, 0x01,	/* ALS, application */
	0x85, 0x03,				/* report id 3 */
	0x0A, 0x16, 0x03, 0x15, 0x00, 0x25, 0x05, 0x75, 0x08, 0x95, 0x01,
	0xA1, 0x02, 0x0A, 0x40, 0x08, 0x0A, 0x41, 0x08, 0x0A, 0x42, 0x08,
	0x0A, 0x43, 0x08, 0x0A, 0x44, 0x08, 0x0A, 0x45, 0x08, 0xB1, 0x00,
	0xC0,
	0x0A, 0x0E, 0x03, 0x15, 0x00, 0x27, 0xFF, 0xFF, 0x00, 0x00,
	0x75, 0x20, 0x95, 0x01, 0x66, 0x01, 0x10, 0x55, 0x0D, 0xB1, 0x02,
	0xA4,					/* push */
	0x06, 0x00, 0xFF, 0x09, 0x01,		/* vendor usage 1 */
	0x15, 0x00, 0x26, 0xFF, 0x0F, 0x75, 0x0C, 0x95, 0x02,
	0x65, 0x00, 0x55, 0x00, 0x81, 0x02,
	0xB4,					/* pop */
	0x75, 0x08, 0x95, 0x01, 0x81, 0x03,	/* pad byte */
	0x0A, 0xD1, 0x04,			/* illuminance */
	0x15, 0x00, 0x26, 0x50, 0xC3,		/* 0..50000 */
	0x67, 0xE1, 0x00, 0x00, 0x01,		/* lux */
	0x55, 0xFE,				/* -2 */
	0x75, 0x10, 0x95, 0x01, 0x81, 0x02,
	0xFE, 0x02, 0x10, 0xAA, 0x55,		/* long item */
	0xC0,
	0x05, 0x20, 0x09, 0x11, 0xA1, 0x01,	/* human presence */
	0x85, 0x04,
	0x0A, 0xB1, 0x04, 0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x01,
	0x65, 0x00, 0x55, 0x00, 0x81, 0x02,
	0x75, 0x07, 0x95, 0x01, 0x81, 0x03,
	0xC0
};

static int
parse(const unsigned char *d, size_t n, struct tr_hid_layout *l,
    struct tr_err *err)
{
	return tr_hid_parse("desc", d, n, l, err);
}

/* The field of the layout with usage u and kind k, or NULL. */
static const struct tr_hid_field *
field(const struct tr_hid_layout *l, enum tr_hid_kind k, uint32_t u)
{
	size_t i;

	for (i = 0; i < l->n_fields; i++)
		if (l->fields[i].kind == k && l->fields[i].usage == u)
			return &l->fields[i];
	return NULL;
}

void
hid_spec_als(void)
{
	/* state 2 (ready), event 4 (data updated), 1234.5 lx, 6500 K,
	 * x 0.3127, y 0.3290 */
	static const unsigned char rep[] = { 0x02, 0x04, 0x39, 0x30, 0x64,
	    0x19, 0x37, 0x0C, 0xDA, 0x0C };
	struct tr_hid_layout l;
	struct tr_hid_field f;
	struct tr_err err = TR_ERR_INIT;
	double v = 0;

	CHECK_INT(parse(spec_als, sizeof(spec_als), &l, &err), 0);
	CHECK_INT(l.numbered, 0);
	CHECK_INT(l.n_colls, 7);
	CHECK_INT(l.colls[0].usage, TR_HID_USAGE_ALS);
	CHECK_INT(l.colls[0].type, 0);
	CHECK_INT(l.bits[TR_HID_INPUT][0], 80);
	CHECK_INT(l.bits[TR_HID_FEATURE][0], 4 * 8 + 32 + 3 * 16);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), 0);
	CHECK_INT(f.report_id, 0);
	CHECK_INT(f.bit_offset, 16);
	CHECK_INT(f.bit_size, 16);
	CHECK_INT(f.is_signed, 0);
	CHECK_INT(f.logical_min, 0);
	CHECK_INT(f.logical_max, 65535);	/* 0xFFFF, not -1 */
	CHECK_INT(f.unit, TR_HID_UNIT_LUX);
	CHECK_INT(f.unit_exponent, -1);
	CHECK_INT(f.flags, TR_HID_F_CONSTANT | TR_HID_F_VARIABLE);
	CHECK_INT(tr_hid_decode(&f, rep, sizeof(rep), &v, &err), 0);
	CHECK_NEAR(v, 1234.5, 1e-9);
	tr_hid_layout_release(&l);
}

void
hid_spec_als_fields(void)
{
	static const unsigned char rep[] = { 0x02, 0x04, 0x39, 0x30, 0x64,
	    0x19, 0x37, 0x0C, 0xDA, 0x0C };
	const struct tr_hid_field *f;
	struct tr_hid_layout l;
	struct tr_err err = TR_ERR_INIT;
	double v = 0;

	CHECK_INT(parse(spec_als, sizeof(spec_als), &l, &err), 0);
	/* The modifier sits in the high nibble of the usage id. */
	f = field(&l, TR_HID_FEATURE, 0x0020E4D1);
	CHECK(f != NULL);
	if (f != NULL) {
		CHECK_INT(f->logical_max, 10000);
		CHECK_INT(f->unit_exponent, -2);
		CHECK_INT(f->bit_offset, 64);
	}
	f = field(&l, TR_HID_FEATURE, 0x002024D1);
	CHECK(f != NULL && f->logical_max == 65535 && f->unit_exponent == -1);
	f = field(&l, TR_HID_FEATURE, 0x0020030E);
	CHECK(f != NULL && f->logical_max == 0xFFFFFFFFLL &&
	    f->bit_size == 32);
	/* An array item keeps its first usage and its report count. */
	f = field(&l, TR_HID_INPUT, 0x00200810);
	CHECK(f != NULL && f->bit_offset == 8 && f->count == 1 &&
	    !(f->flags & TR_HID_F_VARIABLE));
	CHECK(f != NULL && f->collection >= 0 &&
	    l.colls[f->collection].usage == 0x00200202);
	f = field(&l, TR_HID_INPUT, 0x002004D2);	/* colour temp. */
	CHECK(f != NULL && f->unit == 0x00010001 && f->unit_exponent == 0);
	if (f != NULL) {
		CHECK_INT(tr_hid_decode(f, rep, sizeof(rep), &v, &err), 0);
		CHECK_NEAR(v, 6500, 0);
	}
	f = field(&l, TR_HID_INPUT, 0x002004D5);	/* chromaticity y */
	CHECK(f != NULL && f->unit_exponent == -4);
	if (f != NULL) {
		CHECK_INT(tr_hid_decode(f, rep, sizeof(rep), &v, &err), 0);
		CHECK_NEAR(v, 0.3290, 1e-12);
	}
	tr_hid_layout_release(&l);
}

void
hid_modelled_als(void)
{
	/* 412.34 lx, channels 0x123 and 0x456 */
	static const unsigned char rep[] = { 0x03, 0x23, 0x61, 0x45, 0x00,
	    0x12, 0xA1 };
	const struct tr_hid_field *g;
	struct tr_hid_layout l;
	struct tr_hid_field f;
	struct tr_err err = TR_ERR_INIT;
	int64_t raw = 0;
	double v = 0;

	CHECK_INT(parse(modelled_als, sizeof(modelled_als), &l, &err), 0);
	CHECK_INT(l.numbered, 1);
	CHECK_INT(l.n_colls, 3);
	CHECK_INT(l.colls[0].type, 1);		/* application */
	CHECK_INT(l.bits[TR_HID_INPUT][3], 48);
	CHECK_INT(l.bits[TR_HID_INPUT][4], 8);
	CHECK_INT(l.bits[TR_HID_FEATURE][3], 40);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), 0);
	CHECK_INT(f.report_id, 3);
	CHECK_INT(f.bit_offset, 32);
	CHECK_INT(f.bit_size, 16);
	CHECK_INT(f.logical_max, 50000);	/* 0xC350, not -15536 */
	CHECK_INT(f.unit_exponent, -2);
	CHECK_INT(f.unit, TR_HID_UNIT_LUX);
	CHECK_INT(tr_hid_decode(&f, rep, sizeof(rep), &v, &err), 0);
	CHECK_NEAR(v, 412.34, 1e-9);
	/* Push and Pop: the vendor channels have their own page and size,
	 * the report id survives the Pop. */
	g = field(&l, TR_HID_INPUT, 0xFF000001);
	CHECK(g != NULL && g->count == 2 && g->bit_size == 12 &&
	    g->bit_offset == 0 && g->report_id == 3 && g->logical_max == 4095);
	if (g != NULL) {
		CHECK_INT(tr_hid_extract(g, rep, sizeof(rep), &raw, &err), 0);
		CHECK_INT(raw, 0x123);
	}
	g = field(&l, TR_HID_INPUT, 0);			/* the pad byte */
	CHECK(g != NULL && g->bit_offset == 24 && g->bit_size == 8);
	g = field(&l, TR_HID_INPUT, 0x002004B1);	/* presence */
	CHECK(g != NULL && g->report_id == 4 && g->bit_size == 1 &&
	    g->collection == 2 && l.colls[2].usage == 0x00200011);
	tr_hid_layout_release(&l);
}

void
hid_decode_checks(void)
{
	static const unsigned char other[] = { 0x04, 0x01 };
	static const unsigned char high[] = { 0x03, 0, 0, 0, 0, 0xFF, 0xFF };
	static const unsigned char zero[] = { 0x03, 0, 0, 0, 0, 0, 0 };
	static const unsigned char shrt[] = { 0x03, 0, 0, 0, 0, 0x12 };
	/* signed 12 bits at bit 4, -2048..2047, exponent -1, no report id */
	static const unsigned char sdesc[] = {
		0x05, 0x20, 0x09, 0x41, 0xA1, 0x01,
		0x75, 0x04, 0x95, 0x01, 0x81, 0x03,
		0x0A, 0xD1, 0x04, 0x16, 0x00, 0xF8, 0x26, 0xFF, 0x07,
		0x55, 0x0F, 0x75, 0x0C, 0x95, 0x01, 0x81, 0x02, 0xC0
	};
	static const unsigned char sneg[] = { 0xE0, 0xFF };	/* -2 */
	static const unsigned char smin[] = { 0x00, 0x80 };	/* -2048 */
	struct tr_hid_layout l;
	struct tr_hid_field f;
	struct tr_err err = TR_ERR_INIT;
	double v = -1;

	CHECK_INT(parse(modelled_als, sizeof(modelled_als), &l, &err), 0);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), 0);
	tr_hid_layout_release(&l);
	CHECK_INT(tr_hid_decode(&f, other, sizeof(other), &v, &err), 1);
	CHECK_INT(tr_hid_decode(&f, high, sizeof(high), &v, &err), TR_ERANGE);
	CHECK_STR(err.msg, "value 65535 outside the logical range 0..50000");
	CHECK_INT(tr_hid_decode(&f, zero, sizeof(zero), &v, &err), 0);
	CHECK_NEAR(v, 0, 0);
	CHECK_INT(tr_hid_decode(&f, shrt, sizeof(shrt), &v, &err), TR_EPARSE);
	CHECK_STR(err.msg, "report of 5 data bytes is too short for bits "
	    "32..47");
	CHECK_INT(tr_hid_decode(&f, shrt, 0, &v, &err), TR_EPARSE);

	CHECK_INT(parse(sdesc, sizeof(sdesc), &l, &err), 0);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), 0);
	tr_hid_layout_release(&l);
	CHECK_INT(f.is_signed, 1);
	CHECK_INT(f.bit_offset, 4);
	CHECK_INT(f.logical_min, -2048);
	CHECK_INT(tr_hid_decode(&f, sneg, sizeof(sneg), &v, &err), 0);
	CHECK_NEAR(v, -0.2, 1e-12);
	CHECK_INT(tr_hid_decode(&f, smin, sizeof(smin), &v, &err), 0);
	CHECK_NEAR(v, -204.8, 1e-9);
}

/* Unit Exponent forms, and a physical range. */
void
hid_exponent_and_physical(void)
{
	static const struct { unsigned char b; int e; } ex[] = {
		{ 0x00, 0 }, { 0x07, 7 }, { 0x08, -8 }, { 0x0C, -4 },
		{ 0x0F, -1 }, { 0xFE, -2 }, { 0xF8, -8 }
	};
	unsigned char d[] = {
		0x05, 0x20, 0x09, 0x41, 0xA1, 0x01,
		0x0A, 0xD1, 0x04, 0x15, 0x00, 0x26, 0xFF, 0x00,
		0x55, 0x00, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02, 0xC0
	};
	/* logical 0..255 onto physical 0..1000, exponent 1 */
	static const unsigned char phys[] = {
		0x05, 0x20, 0x09, 0x41, 0xA1, 0x01,
		0x0A, 0xD1, 0x04, 0x15, 0x00, 0x26, 0xFF, 0x00,
		0x35, 0x00, 0x46, 0xE8, 0x03, 0x55, 0x01,
		0x75, 0x08, 0x95, 0x01, 0x81, 0x02, 0xC0
	};
	static const unsigned char r51[] = { 51 };
	struct tr_hid_layout l;
	struct tr_hid_field f;
	struct tr_err err = TR_ERR_INIT;
	char buf[600];
	double v = 0;
	size_t i;

	for (i = 0; i < sizeof(ex) / sizeof(ex[0]); i++) {
		d[15] = ex[i].b;
		CHECK_INT(parse(d, sizeof(d), &l, &err), 0);
		CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), 0);
		CHECK_INT(f.unit_exponent, ex[i].e);
		tr_hid_layout_release(&l);
	}
	d[15] = 0x20;
	CHECK_INT(parse(d, sizeof(d), &l, &err), TR_EPARSE);
	tr_err_format(&err, buf, sizeof(buf));
	CHECK_STR(buf, "desc: byte 14: unit exponent 0x20 is not within "
	    "-8..7");
	CHECK_INT(parse(phys, sizeof(phys), &l, &err), 0);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), 0);
	tr_hid_layout_release(&l);
	CHECK_INT(tr_hid_decode(&f, r51, 1, &v, &err), 0);
	CHECK_NEAR(v, 2000, 1e-9);			/* 200 * 10^1 */
}

/* Usage Minimum/Maximum ranges, extended usages, the last usage
 * repeating past the list. */
void
hid_usage_ranges(void)
{
	static const unsigned char d[] = {
		0x05, 0x09, 0x19, 0x01, 0x29, 0x03,	/* buttons 1..3 */
		0x09, 0x07,				/* and button 7 */
		0xA1, 0x01,
		0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x06, 0x81, 0x02,
		0x0B, 0x30, 0x00, 0x01, 0x00,		/* 0x00010030 */
		0x15, 0x81, 0x25, 0x7F, 0x75, 0x08, 0x95, 0x01, 0x81, 0x06,
		0xC0
	};
	const struct tr_hid_field *f;
	struct tr_hid_layout l;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(parse(d, sizeof(d), &l, &err), 0);
	/* the collection takes the first usage; the buttons have none */
	CHECK_INT(l.colls[0].usage, 0x00090001);
	f = field(&l, TR_HID_INPUT, 0x00010030);
	CHECK(f != NULL && f->is_signed && f->logical_min == -127 &&
	    f->bit_offset == 6 && (f->flags & TR_HID_F_RELATIVE));
	tr_hid_layout_release(&l);
	{
		static const unsigned char e[] = {
			0x05, 0x09, 0x19, 0x01, 0x29, 0x03, 0x09, 0x07,
			0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x06,
			0x81, 0x02
		};

		CHECK_INT(parse(e, sizeof(e), &l, &err), 0);
		CHECK_INT(l.n_fields, 4);	/* 1, 2, 3, then 7 x 3 */
		if (l.n_fields == 4) {
			CHECK_INT(l.fields[0].usage, 0x00090001);
			CHECK_INT(l.fields[2].usage, 0x00090003);
			CHECK_INT(l.fields[3].usage, 0x00090007);
			CHECK_INT(l.fields[3].count, 3);
			CHECK_INT(l.fields[3].bit_offset, 3);
		}
		tr_hid_layout_release(&l);
	}
}

/* A descriptor that must fail with code and exactly this formatted
 * message. */
static void
bad(int line, const unsigned char *d, size_t n, int code, const char *msg)
{
	struct tr_hid_layout l;
	struct tr_err err = TR_ERR_INIT;
	char buf[700];
	int rc = parse(d, n, &l, &err);

	tr_err_format(&err, buf, sizeof(buf));
	if (rc != code)
		test_fail(__FILE__, line, "rc %d, expected %d (%s)", rc, code,
		    buf);
	if (strcmp(buf, msg) != 0)
		test_fail(__FILE__, line, "'%s', expected '%s'", buf, msg);
	if (l.fields != NULL || l.colls != NULL || l.n_fields != 0)
		test_fail(__FILE__, line, "layout not released");
	tr_hid_layout_release(&l);
}

#define BAD(code, msg, ...) do { \
	static const unsigned char d_[] = { __VA_ARGS__ }; \
	bad(__LINE__, d_, sizeof(d_), code, msg); } while (0)

void
hid_malformed(void)
{
	unsigned char *big;
	unsigned char deep[2 * (TR_HID_MAX_DEPTH + 1)];
	size_t i;

	BAD(TR_EPARSE, "desc: byte 2: item 0x26 needs 2 data bytes, the "
	    "descriptor ends after 1", 0x05, 0x20, 0x26, 0xFF);
	BAD(TR_EPARSE, "desc: byte 0: item 0x05 needs 1 data byte, the "
	    "descriptor ends after 0", 0x05);
	BAD(TR_EPARSE, "desc: byte 2: pop without push", 0xA4, 0xB4, 0xB4);
	BAD(TR_EPARSE, "desc: byte 0: collection is not closed",
	    0xA1, 0x01, 0xA1, 0x00, 0xC0);
	BAD(TR_EPARSE, "desc: byte 3: end collection without an open "
	    "collection", 0xA1, 0x01, 0xC0, 0xC0);
	BAD(TR_EPARSE, "desc: byte 6: input item with report size 0",
	    0x09, 0x01, 0x75, 0x00, 0x95, 0x01, 0x81, 0x02);
	BAD(TR_ETOOBIG, "desc: byte 0: report count 65535 above the cap of "
	    "4096", 0x96, 0xFF, 0xFF);
	BAD(TR_ETOOBIG, "desc: byte 0: report size 4294967295 above the cap "
	    "of 256 bits", 0x77, 0xFF, 0xFF, 0xFF, 0xFF);
	BAD(TR_ETOOBIG, "desc: byte 8: feature report 0 is longer than 4096 "
	    "bytes", 0x75, 0xFF, 0x95, 0x80, 0xB1, 0x02, 0x95, 0x01, 0xB1,
	    0x02);
	BAD(TR_EPARSE, "desc: byte 0: report id 0 is not within 1..255",
	    0x85, 0x00);
	BAD(TR_EPARSE, "desc: byte 6: report id after data items without "
	    "one", 0x75, 0x08, 0x95, 0x01, 0x81, 0x03, 0x85, 0x01);
	BAD(TR_EPARSE, "desc: byte 0: usage maximum without a usage minimum",
	    0x29, 0x05);
	BAD(TR_EPARSE, "desc: byte 2: usage minimum without a usage maximum",
	    0x75, 0x01, 0x19, 0x01, 0x95, 0x01, 0x81, 0x02);
	BAD(TR_EPARSE, "desc: byte 2: usage maximum 0x00000001 below or on "
	    "another page than the usage minimum 0x00000005",
	    0x19, 0x05, 0x29, 0x01);
	BAD(TR_EPARSE, "desc: byte 0: item 0x0d has the reserved type 3",
	    0x0D, 0x00);
	BAD(TR_EPARSE, "desc: byte 0: reserved main item tag 0xd", 0xD0);
	BAD(TR_EPARSE, "desc: byte 0: reserved global item tag 0xc", 0xC4);
	BAD(TR_EPARSE, "desc: byte 0: reserved local item tag 0x6", 0x68);
	BAD(TR_EPARSE, "desc: byte 2: long item runs past the end of the "
	    "descriptor", 0x05, 0x20, 0xFE, 0x05, 0x10, 0x01);
	BAD(TR_EPARSE, "desc: byte 0: usage page 0x10000 above 0xffff",
	    0x07, 0x00, 0x00, 0x01, 0x00);
	BAD(TR_EPARSE, "desc: byte 17: logical minimum 5 above logical "
	    "maximum 1", 0x09, 0x01, 0xA1, 0x01, 0x09, 0x02, 0x15, 0x05,
	    0x25, 0x01, 0x75, 0x08, 0x95, 0x01, 0xA4, 0x85, 0x02, 0x81,
	    0x02, 0xC0);
	BAD(TR_EPARSE, "desc: byte 8: input item without a report id (a pop "
	    "undid it) in a descriptor with report ids", 0xA4, 0x85, 0x01,
	    0xB4, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02);
	BAD(TR_ETOOBIG, "desc: byte 8: more than 8 pushes without a pop",
	    0xA4, 0xA4, 0xA4, 0xA4, 0xA4, 0xA4, 0xA4, 0xA4, 0xA4);
	for (i = 0; i <= TR_HID_MAX_DEPTH; i++) {
		deep[2 * i] = 0xA1;
		deep[2 * i + 1] = 0x00;
	}
	bad(__LINE__, deep, sizeof(deep), TR_ETOOBIG, "desc: byte 32: "
	    "collections nested deeper than 16");
	bad(__LINE__, deep, 0, TR_EPARSE, "desc: empty report descriptor");
	big = calloc(TR_HID_MAX_DESCRIPTOR + 1, 1);
	CHECK(big != NULL);
	if (big != NULL)
		bad(__LINE__, big, TR_HID_MAX_DESCRIPTOR + 1, TR_ETOOBIG,
		    "desc: report descriptor of 4097 bytes, above the cap of "
		    "4096");
	free(big);
}

void
hid_not_found(void)
{
	/* a keyboard-ish descriptor: no sensor */
	static const unsigned char kb[] = { 0x05, 0x01, 0x09, 0x06, 0xA1, 0x01,
	    0x75, 0x08, 0x95, 0x01, 0x81, 0x03, 0xC0 };
	/* an ALS whose illuminance is a feature only */
	static const unsigned char feat[] = { 0x05, 0x20, 0x09, 0x41,
	    0xA1, 0x01, 0x0A, 0xD1, 0x04, 0x75, 0x10, 0x95, 0x01, 0xB1, 0x02,
	    0xC0 };
	/* an illuminance input in an infrared light sensor (0x42) */
	static const unsigned char ir[] = { 0x05, 0x20, 0x09, 0x42,
	    0xA1, 0x01, 0x0A, 0xD1, 0x04, 0x75, 0x10, 0x95, 0x01, 0x81, 0x02,
	    0xC0 };
	/* an ALS whose illuminance is in kelvin */
	static const unsigned char kel[] = { 0x05, 0x20, 0x09, 0x41,
	    0xA1, 0x01, 0x0A, 0xD1, 0x04, 0x67, 0x01, 0x00, 0x01, 0x00,
	    0x75, 0x10, 0x95, 0x01, 0x81, 0x02, 0xC0 };
	struct tr_hid_layout l;
	struct tr_hid_field f;
	struct tr_err err = TR_ERR_INIT;
	char buf[600];

	CHECK_INT(parse(kb, sizeof(kb), &l, &err), 0);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), TR_ENOTFOUND);
	tr_err_format(&err, buf, sizeof(buf));
	CHECK_STR(buf, "descriptor: no ambient light sensor (usage page 0x20, "
	    "usage 0x41)");
	tr_hid_layout_release(&l);
	CHECK_INT(parse(ir, sizeof(ir), &l, &err), 0);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), TR_ENOTFOUND);
	tr_hid_layout_release(&l);
	CHECK_INT(parse(feat, sizeof(feat), &l, &err), 0);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), TR_ENOTFOUND);
	CHECK_STR(err.msg, "ambient light sensor (collection at byte 4) has "
	    "no illuminance input field (usage 0x04d1)");
	tr_hid_layout_release(&l);
	CHECK_INT(parse(kel, sizeof(kel), &l, &err), 0);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), TR_EPARSE);
	CHECK_STR(err.msg, "illuminance field (item at byte 18) has unit "
	    "0x00010001, not lux (0x010000e1)");
	tr_hid_layout_release(&l);
}

void
hid_capture_arithmetic(void)
{
	static const double ref[] = { 400, 402, 404, 406 };	/* 403 */
	static const double smp[] = { 100, 101, 99 };		/* 100 */
	struct tr_hid_reading r, s, one;
	struct tr_err err = TR_ERR_INIT;
	double t = 0, u = 0, e;

	CHECK_INT(tr_hid_reading_stats(ref, 4, &r, &err), 0);
	CHECK_NEAR(r.mean, 403, 1e-12);
	CHECK_NEAR(r.sd, sqrt(20.0 / 3), 1e-12);	/* (9+1+1+9)/3 */
	CHECK_INT(tr_hid_reading_stats(smp, 3, &s, &err), 0);
	CHECK_NEAR(s.sd, 1, 1e-12);
	CHECK_INT(tr_hid_reading_stats(smp, 1, &one, &err), 0);
	CHECK_NEAR(one.sd, 0, 0);
	CHECK_INT(tr_hid_reading_stats(smp, 0, &one, &err), TR_EUSAGE);
	CHECK_INT(tr_hid_transmittance(&r, &s, 30, &t, &u, &err), 0);
	CHECK_NEAR(t, 100.0 / 403, 1e-15);
	e = sqrt(pow(1.0 / 403, 2) + pow(100 * sqrt(20.0 / 3) / (403.0 * 403),
	    2));
	CHECK_NEAR(u, e, 1e-15);
	/* relative form: (u/T)^2 = (sd_s/E_s)^2 + (sd_r/E_r)^2 */
	CHECK_NEAR(u / t, sqrt(pow(1 / 100.0, 2) + 20.0 / 3 / (403.0 * 403)),
	    1e-12);
	CHECK_INT(tr_hid_transmittance(&s, &r, 45, &t, &u, &err), TR_ERANGE);
	CHECK_STR(err.msg, "sample reading 403 lx at 45 degrees is above the "
	    "reference 100 lx");
	s.mean = -0.5;
	CHECK_INT(tr_hid_transmittance(&r, &s, 75, &t, &u, &err), TR_ERANGE);
	CHECK_STR(err.msg, "sample reading -0.5 lx at 75 degrees is negative");
	s.mean = 0;
	CHECK_INT(tr_hid_transmittance(&r, &s, 80, &t, &u, &err), 0);
	CHECK_NEAR(t, 0, 0);
	CHECK_NEAR(u, 1.0 / 403, 1e-15);
	r.mean = 0;
	CHECK_INT(tr_hid_transmittance(&r, &s, 0, &t, &u, &err), TR_ERANGE);
	CHECK_STR(err.msg, "reference reading 0 lx is not above 0");
}

/* The CSV the capture writes is one the sphere-curve reader takes. */
void
hid_csv_roundtrip(void)
{
	static const double th[] = { 0, 2.5, 30, 75 };
	static const double t[] = { 0.24, 0.2391234, 0.203, 0 };
	static const double u[] = { 0.0008, 0.00075, 0.001, 0.000612 };
	struct tr_sphere_curve c;
	struct tr_buf b;
	struct tr_err err = TR_ERR_INIT;

	tr_buf_init(&b, 0);
	memset(&c, 0, sizeof(c));
	CHECK_INT(tr_hid_sphere_csv(&b, "first\nsecond\x01line", 4, th, t, u,
	    &err), 0);
	CHECK_CONTAINS((const char *)b.data, "# first\n# second?line\n"
	    "theta_deg,value,uncertainty\n0,0.240000,0.000800\n"
	    "2.5,0.239123,0.000750\n");
	CHECK_INT(tr_ingest_sphere_csv("c.csv", b.data, b.len, -1, &c, &err),
	    0);
	CHECK_INT(c.n, 4);
	if (c.n == 4) {
		CHECK_NEAR(c.theta_deg[1], 2.5, 0);
		CHECK_NEAR(c.value[1], 0.239123, 1e-12);
		CHECK_NEAR(c.uncertainty[3], 0.000612, 1e-12);
	}
	tr_sphere_curve_release(&c);
	tr_buf_release(&b);
}

void
hid_parse_id(void)
{
	unsigned v = 0, p = 0;

	CHECK_INT(tr_hid_parse_id("04d8:0B41", &v, &p), 0);
	CHECK_INT(v, 0x04d8);
	CHECK_INT(p, 0x0b41);
	CHECK_INT(tr_hid_parse_id("1:2", &v, &p), 0);
	CHECK_INT(p, 2);
	CHECK_INT(tr_hid_parse_id("04d8", &v, &p), -1);
	CHECK_INT(tr_hid_parse_id("04d8:", &v, &p), -1);
	CHECK_INT(tr_hid_parse_id(":0b41", &v, &p), -1);
	CHECK_INT(tr_hid_parse_id("04d8:0b41x", &v, &p), -1);
	CHECK_INT(tr_hid_parse_id("104d8:0b41", &v, &p), -1);
	CHECK_INT(tr_hid_parse_id("04g8:0b41", &v, &p), -1);
}

void
hid_replay_fixture(void)
{
	struct tr_hid_replay r;
	struct tr_hid_layout l;
	struct tr_hid_field f;
	struct tr_buf b;
	struct tr_err err = TR_ERR_INIT;
	char path[1024];
	size_t i, k, ok = 0, other = 0, range = 0;
	double v;
	int rc;

	snprintf(path, sizeof(path), "%s/fixtures/hid/als-session.txt",
	    test_srcdir());
	tr_buf_init(&b, 0);
	CHECK_INT(tr_file_read(path, 0, &b, &err), 0);
	CHECK_INT(tr_hid_replay_parse("s.txt", b.data, b.len, &r, &err), 0);
	tr_buf_release(&b);
	CHECK_INT(r.vid, 0x04d8);
	CHECK_INT(r.pid, 0x0b41);
	CHECK_STR(r.product, "ALS-2 illuminance head");
	CHECK_STR(r.serial, "0001");
	CHECK_INT(r.n_readings, 17);
	CHECK_INT(r.descriptor_len, sizeof(modelled_als));
	CHECK(r.descriptor_len == sizeof(modelled_als) &&
	    memcmp(r.descriptor, modelled_als, sizeof(modelled_als)) == 0);
	if (r.n_readings == 17) {
		CHECK_INT(r.readings[0].reference, 1);
		CHECK_NEAR(r.readings[16].theta_deg, 75, 0);
	}
	CHECK_INT(parse(r.descriptor, r.descriptor_len, &l, &err), 0);
	CHECK_INT(tr_hid_find_illuminance(&l, &f, &err), 0);
	tr_hid_layout_release(&l);
	for (i = 0; i < r.n_readings; i++)
		for (k = r.readings[i].first; k < r.readings[i].first +
		    r.readings[i].n; k++) {
			rc = tr_hid_decode(&f, r.data + r.report_off[k],
			    r.report_len[k], &v, &err);
			if (rc == 0 && v > 0 && v < 500)
				ok++;
			else if (rc == 1)
				other++;
			else if (rc == TR_ERANGE)
				range++;
		}
	CHECK_INT(ok, 17 * 22);
	CHECK_INT(range, 1);
	CHECK(other > 17);
	tr_hid_replay_release(&r);
}

static void
replay_bad(int line, const char *text, const char *msg)
{
	struct tr_hid_replay r;
	struct tr_err err = TR_ERR_INIT;
	char buf[700];

	if (tr_hid_replay_parse("r.txt", (const unsigned char *)text,
	    strlen(text), &r, &err) == 0)
		test_fail(__FILE__, line, "accepted");
	tr_err_format(&err, buf, sizeof(buf));
	if (strcmp(buf, msg) != 0)
		test_fail(__FILE__, line, "'%s', expected '%s'", buf, msg);
	if (r.descriptor != NULL || r.readings != NULL)
		test_fail(__FILE__, line, "not released");
	tr_hid_replay_release(&r);
}

#define RHEAD "transreg-hid-replay/1\ndevice 1:2\ndescriptor 05 20\n"

void
hid_replay_errors(void)
{
	struct tr_hid_replay r;
	struct tr_err err = TR_ERR_INIT;
	const char *ok = "# c\n\ntransreg-hid-replay/1\ndevice 1:2\n"
	    "product  A B \ndescriptor 0520 09\ndescriptor 41\n"
	    "reading reference\nreport 01\nreport 0203\nreading 2.5\n"
	    "reading 10\nreport ff\n";

	CHECK_INT(tr_hid_replay_parse("r.txt", (const unsigned char *)ok,
	    strlen(ok), &r, &err), 0);
	CHECK_STR(r.product, "A B");
	CHECK_INT(r.descriptor_len, 4);
	CHECK_INT(r.n_reports, 3);
	CHECK_INT(r.n_readings, 3);
	if (r.n_reports == 3 && r.n_readings == 3) {
		CHECK_INT(r.report_len[1], 2);
		CHECK_INT(r.data[r.report_off[1] + 1], 3);
		CHECK_INT(r.readings[1].n, 0);
		CHECK_INT(r.readings[2].first, 2);
	}
	tr_hid_replay_release(&r);
	replay_bad(__LINE__, "device 1:2\n", "r.txt:1:1: expected the first "
	    "line 'transreg-hid-replay/1'");
	replay_bad(__LINE__, "transreg-hid-replay/1\ndescriptor 05\n",
	    "r.txt: no 'device' line");
	replay_bad(__LINE__, "transreg-hid-replay/1\ndevice 1:2\n"
	    "reading reference\n", "r.txt:3:1: 'reading' before the "
	    "'descriptor'");
	replay_bad(__LINE__, RHEAD "report 01\n", "r.txt:4:1: 'report' "
	    "before the first 'reading'");
	replay_bad(__LINE__, RHEAD "reading reference\nreport 0g\n",
	    "r.txt:5:8: report: expected pairs of hex digits, got '0g'");
	replay_bad(__LINE__, RHEAD "reading reference\nreport 012\n",
	    "r.txt:5:10: report: expected pairs of hex digits, got '2'");
	replay_bad(__LINE__, RHEAD "reading 0\n", "r.txt:4:9: the first "
	    "reading must be 'reading reference'");
	replay_bad(__LINE__, RHEAD "reading reference\nreading 10\n"
	    "reading 5\n", "r.txt:6:9: angle '5' is not above the previous "
	    "one, 10 (line 5)");
	replay_bad(__LINE__, RHEAD "reading reference\nreading 91\n",
	    "r.txt:5:9: angle '91' is out of range (0 to 90)");
	replay_bad(__LINE__, RHEAD "reading reference\nproduct x\n",
	    "r.txt:5:1: 'product' after the first reading");
	replay_bad(__LINE__, RHEAD "frob 1\n", "r.txt:4:1: unknown keyword "
	    "'frob'");
	replay_bad(__LINE__, RHEAD "device 3:4\n", "r.txt:4:1: 'device' "
	    "given twice");
	replay_bad(__LINE__, RHEAD, "r.txt: no 'reading' line");
	replay_bad(__LINE__, "transreg-hid-replay/1\ndevice 12345:1\n",
	    "r.txt:2:1: expected 'device VID:PID' (hex)");
}
