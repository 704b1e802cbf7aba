/* test_common.c - strict numbers, buffers, hashes. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/buf.h"
#include "common/hash.h"
#include "common/num.h"
#include "common/xmlw.h"
#include "num/klems.h"
#include "tests/unit/test.h"


void
num_accepts_plain(void)
{
	const char *why = NULL;
	double v = 0;

	CHECK_INT(tr_parse_double("0.5", 0, 1, &v, &why), 0);
	CHECK_NEAR(v, 0.5, 0);
	CHECK_INT(tr_parse_double("-1.25e2", -200, 0, &v, &why), 0);
	CHECK_NEAR(v, -125, 0);
	CHECK_INT(tr_parse_double("+7", 0, 10, &v, &why), 0);
	CHECK_NEAR(v, 7, 0);
}

void
num_rejects_junk(void)
{
	const char *why = NULL;
	double v;
	long l;

	CHECK_INT(tr_parse_double("0.5x", 0, 1, &v, &why), -1);
	CHECK_STR(why, "not a number");
	CHECK_INT(tr_parse_double("nan", 0, 1, &v, &why), -1);
	CHECK_STR(why, "not finite");
	CHECK_INT(tr_parse_double("-inf", -1e9, 1, &v, &why), -1);
	CHECK_STR(why, "not finite");
	CHECK_INT(tr_parse_double("1e999", 0, HUGE_VAL, &v, &why), -1);
	CHECK_STR(why, "not finite");
	CHECK_INT(tr_parse_double("0x10", 0, 100, &v, &why), -1);
	CHECK_STR(why, "not a number");
	CHECK_INT(tr_parse_double(" 1", 0, 100, &v, &why), -1);
	CHECK_INT(tr_parse_double("", 0, 100, &v, &why), -1);
	CHECK_STR(why, "empty");
	CHECK_INT(tr_parse_double("1.5", 0, 1, &v, &why), -1);
	CHECK_STR(why, "out of range");
	CHECK_INT(tr_parse_double("e5", 0, 1, &v, &why), -1);
	CHECK_INT(tr_parse_long("12a", 0, 100, &l, &why), -1);
	CHECK_INT(tr_parse_long("99999999999999999999", 0, 100, &l, &why),
	    -1);
	CHECK_STR(why, "out of range");
}

/* tr_parse_double against libc's strtod (correctly rounded): the same
 * bits for every plain decimal it accepts (its fast path for short
 * mantissas and small exponents, and the tokens beyond it), the same
 * refusal of malformed ones.  The tokens come from a fixed LCG: mantissas
 * of 1 to 24 digits with leading zeros, a point anywhere, exponents from
 * -40 to 40, signs; values near powers of two and halfway cases. */
static unsigned long
lcg(unsigned long *st)
{
	*st = *st * 6364136223846793005UL + 1442695040888963407UL;
	return *st >> 33;
}

void
num_parse_matches_strtod(void)
{
	static const char *const fixed[] = {
		"0", "-0", "+0", "0.0", "-0.0", ".5", "5.", "-.5e-3", "1e22",
		"1e23", "9007199254740992", "9007199254740993",
		"9007199254740994e-5", "4.35", "0.1", "0.3", "2.675",
		"1.7976931348623157e308", "2.2250738585072014e-308", "4.9e-324",
		"0.000000000000000000000000001", "123456789012345678901",
		"0.15915494309189535", "3.141592653589793238462643383279",
		"1e-22", "1e-23", "00000000000000000000000000001.5",
		"1.00000000000000000000000000000", "0e999999999", "8.5e+01",
		"0.2e0", "6.02214076E23"
	};
	static const char *const bad[] = {
		"1e", "1e+", "1e-", ".", "+", "-", "1..2", "1e5.5", "--1",
		"1-", "+-1", "1e5e5", ".e5", "1.2.3", "e", "1E+-5"
	};
	char tok[64], *end;
	const char *why = NULL;
	unsigned long st = 12345;
	double v, w;
	size_t i;
	int k, n;

	for (i = 0; i < sizeof(fixed) / sizeof(fixed[0]); i++) {
		w = strtod(fixed[i], &end);
		CHECK_INT(tr_parse_double(fixed[i], -HUGE_VAL, HUGE_VAL, &v,
		    &why), 0);
		CHECK(memcmp(&v, &w, sizeof(v)) == 0);
	}
	for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		CHECK_INT(tr_parse_double(bad[i], -HUGE_VAL, HUGE_VAL, &v,
		    &why), -1);
		CHECK_STR(why, "not a number");
	}
	for (i = 0; i < 200000; i++) {
		int nd = 1 + (int)(lcg(&st) % 24), pt = (int)(lcg(&st) % 26);

		n = 0;
		if (lcg(&st) % 4 == 0)
			tok[n++] = lcg(&st) % 2 ? '-' : '+';
		for (k = 0; k < nd; k++) {
			if (k == pt)
				tok[n++] = '.';
			tok[n++] = (char)('0' + (k == 0 && lcg(&st) % 3 == 0 ?
			    0 : lcg(&st) % 10));
		}
		if (lcg(&st) % 2)
			n += snprintf(tok + n, sizeof(tok) - (size_t)n, "%s%ld",
			    lcg(&st) % 2 ? "e" : "E",
			    (long)(lcg(&st) % 81) - 40);
		tok[n] = '\0';
		w = strtod(tok, &end);
		CHECK_INT(tr_parse_double(tok, -HUGE_VAL, HUGE_VAL, &v, &why),
		    0);
		if (memcmp(&v, &w, sizeof(v)) != 0) {
			test_fail(__FILE__, __LINE__, "'%s': %a, strtod %a",
			    tok, v, w);
			return;
		}
	}
	/* doubles printed with 17 digits read back to themselves */
	for (i = 0; i < 100000; i++) {
		double x = (double)lcg(&st) / (double)(1UL << 31) *
		    pow(10, (double)(lcg(&st) % 30) - 15);

		snprintf(tok, sizeof(tok), "%.*g", 1 + (int)(i % 17), x);
		w = strtod(tok, &end);
		CHECK_INT(tr_parse_double(tok, -HUGE_VAL, HUGE_VAL, &v, &why),
		    0);
		CHECK(memcmp(&v, &w, sizeof(v)) == 0);
	}
}

void
buf_caps_growth(void)
{
	struct tr_buf b;
	struct tr_err err = TR_ERR_INIT;

	tr_buf_init(&b, 10);
	CHECK_INT(tr_buf_add(&b, "0123456789", 10, &err), 0);
	CHECK_INT(tr_buf_add(&b, "x", 1, &err), TR_ETOOBIG);
	CHECK_INT(b.len, 10);
	tr_buf_release(&b);
}

void
buf_f64_roundtrip(void)
{
	struct tr_buf b;
	struct tr_err err = TR_ERR_INIT;
	double in[3] = { 0.1, -2.5e-300, 1e300 }, out[3];

	tr_buf_init(&b, 0);
	CHECK_INT(tr_buf_add_f64le(&b, in, 3, &err), 0);
	CHECK_INT(b.len, 24);
	CHECK_INT(b.data[7], 0x3f);	/* 0.1 = 0x3fb999999999999a, LE */
	CHECK_INT(b.data[0], 0x9a);
	tr_f64le_decode(b.data, 3, out);
	CHECK(memcmp(in, out, sizeof(in)) == 0);
	tr_buf_release(&b);
}

void
hash_known_vectors(void)
{
	static const char two[] =
	    "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
	static char as[1000];
	char hex[TR_SHA256_HEX];
	struct tr_err err = TR_ERR_INIT;
	struct tr_sha256 h;
	size_t n, k;

	CHECK_INT(tr_hash_global_init(&err), 0);
	tr_sha256_hex("", 0, hex);
	CHECK_STR(hex, "e3b0c44298fc1c149afbf4c8996fb924"
	    "27ae41e4649b934ca495991b7852b855");
	tr_sha256_hex("abc", 3, hex);
	CHECK_STR(hex, "ba7816bf8f01cfea414140de5dae2223"
	    "b00361a396177a9cb410ff61f20015ad");
	/* FIPS 180-2's two-block message, and a million 'a's in uneven
	 * pieces (the incremental path across block boundaries). */
	tr_sha256_hex(two, strlen(two), hex);
	CHECK_STR(hex, "248d6a61d20638b8e5c026930c3e6039"
	    "a33ce45964ff2167f6ecedd419db06c1");
	memset(as, 'a', sizeof(as));
	tr_sha256_init(&h);
	for (n = 0, k = 1; n < 1000000; n += k, k = k * 7 % 997 + 1)
		tr_sha256_update(&h, as, n + k > 1000000 ? 1000000 - n : k);
	tr_sha256_final_hex(&h, hex);
	CHECK_STR(hex, "cdc76e5c9914fb9281a1c7e284d73e67"
	    "f1809a48a497200e046d39ccc7112cd0");
}

void
klems_bases_sum_to_pi(void)
{
	const struct tr_klems_basis *b[3];
	struct tr_klems_patch pt;
	int i, p;

	b[0] = tr_klems_full();
	b[1] = tr_klems_half();
	b[2] = tr_klems_quarter();
	for (i = 0; i < 3; i++) {
		double sum = 0;
		int n = 0;

		for (p = 0; tr_klems_patch(b[i], p, &pt) == 0; p++) {
			sum += pt.lambda_sr;
			n++;
		}
		CHECK_INT(n, b[i]->npatches);
		CHECK_NEAR(sum, M_PI, 1e-12);
	}
	/* Values from the basis tables: Full band 0, 4 and 8. */
	CHECK_NEAR(tr_klems_lambda(b[0], 0), 0.023864, 5e-7);
	CHECK_NEAR(tr_klems_lambda(b[0], 45), 0.022385, 5e-7);
	CHECK_NEAR(tr_klems_lambda(b[0], 144), 0.017537, 5e-7);
	CHECK_NEAR(tr_klems_lambda(b[1], 76), 0.039538, 5e-7);
	CHECK_NEAR(tr_klems_lambda(b[2], 40), 0.080938, 5e-7);
	/* Direction to index, as Radiance's fo_getndx. */
	CHECK_INT(tr_klems_index(b[0], 0, 123), 0);
	CHECK_INT(tr_klems_index(b[0], 10, 0), 1);
	CHECK_INT(tr_klems_index(b[0], 10, 350), 1);	/* straddles 0 */
	CHECK_INT(tr_klems_index(b[0], 10, 23), 2);
	CHECK_INT(tr_klems_index(b[0], 89.9, 0), 133);
	CHECK_INT(tr_klems_index(b[0], 80, 345), 133);
	CHECK_INT(tr_klems_index(b[0], 91, 0), -1);
	CHECK(tr_klems_find("lbnl/klems full") == b[0]);
	CHECK(tr_klems_find("LBNL/Klems Half") == b[1]);
	CHECK(tr_klems_find("nope") == NULL);
}

/* tr_xmlw_g's own rounding (round_sig/put_g) against printf's %.Ng, the
 * independent reference, and tr_xmlw_g_value against strtod of printf's
 * text: random doubles over the whole range of magnitudes, decimal ties
 * and their neighbours (the values where a rounding shortcut goes
 * wrong), powers of ten and the 9...9 carries, for 1 to 17 digits. */
static uint64_t xs_state = 0x9e3779b97f4a7c15ULL;

static uint64_t
xs_next(void)
{
	xs_state ^= xs_state << 13;
	xs_state ^= xs_state >> 7;
	xs_state ^= xs_state << 17;
	return xs_state;
}

static int
g_same(double v, int digits)
{
	char got[TR_XMLW_NUM_MAX], want[64];
	double w;

	tr_xmlw_g(got, v, digits);
	snprintf(want, sizeof(want), "%.*g", digits, v == 0 ? 0.0 : v);
	if (strcmp(got, want) != 0) {
		test_fail(__FILE__, __LINE__, "%a at %d digits: '%s', printf "
		    "'%s'", v, digits, got, want);
		return 0;
	}
	snprintf(want, sizeof(want), "%.*g", digits, v);	/* -0 too */
	w = strtod(want, NULL);
	if (memcmp(&w, &(double){ tr_xmlw_g_value(v, digits) },
	    sizeof(w)) != 0) {
		test_fail(__FILE__, __LINE__, "%a at %d digits: value %a, "
		    "strtod %a", v, digits, tr_xmlw_g_value(v, digits), w);
		return 0;
	}
	return 1;
}

void
xmlw_g_matches_printf(void)
{
	char dec[64];
	double v;
	long i;
	int d, k, bad = 0;

	for (i = 0; i < 200000 && bad < 5; i++) {
		uint64_t r = xs_next();

		/* any finite double, and values of 1e-12..1e6 */
		memcpy(&v, &r, sizeof(v));
		if (!isfinite(v))
			continue;
		d = 1 + (int)(xs_next() % 17);
		bad += !g_same(v, d);
		v = pow(10, (double)(xs_next() % 18000) / 1000 - 12) *
		    ((xs_next() & 1) ? 1 : -1);
		bad += !g_same(v, 1 + (int)(xs_next() % 9));
	}
	/* Ties: an N-digit decimal with a 5 after it, and the doubles
	 * either side of it. */
	for (i = 0; i < 200000 && bad < 5; i++) {
		d = 1 + (int)(xs_next() % 9);
		k = (int)(xs_next() % 40) - 20;
		snprintf(dec, sizeof(dec), "%llu5e%d", (unsigned long long)
		    (xs_next() % 1000000000ULL), k);
		v = strtod(dec, NULL);
		bad += !g_same(v, d);
		bad += !g_same(nextafter(v, 0), d);
		bad += !g_same(nextafter(v, INFINITY), d);
	}
	for (k = -30; k <= 30 && bad < 5; k++)
		for (d = 1; d <= 17; d++) {
			v = pow(10, k);
			bad += !g_same(v, d) + !g_same(nextafter(v, 0), d) +
			    !g_same(-nextafter(v, INFINITY), d) +
			    !g_same(9.99999999999 * v, d) +
			    !g_same(0.5 * v, d) + !g_same(2.5 * v, d);
		}
	bad += !g_same(0, 5) + !g_same(-0.0, 5) + !g_same(DBL_MIN, 5) +
	    !g_same(DBL_MAX, 5) + !g_same(5e-324, 5) + !g_same(1.0 / 3, 5);
	CHECK_INT(bad, 0);
}
