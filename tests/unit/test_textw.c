/* test_textw.c - the one sanitizer (common/textw.h): what ingest refuses,
 * what the writers make of what an older registry still holds, and the
 * comment paragraph writer. */
#include <stdlib.h>

#include "common/textw.h"
#include "ingest/hid.h"
#include "tests/unit/test.h"

static long
check1(const char *s, int flags, char *what)
{
	return tr_text_check(s, strlen(s), flags, what, 64);
}

void
textw_check_single_line(void)
{
	char what[64];

	CHECK_INT(check1("Lumen Sandwich 70 \xc3\xa9\xe2\x82\xac", 0, what),
	    -1);
	CHECK_INT(check1("X\ntouch PWNED", 0, what), 1);
	CHECK_STR(what, "a newline");
	CHECK_INT(check1("ab\tc", 0, what), 2);
	CHECK_STR(what, "a tab");
	CHECK_INT(check1("a\rb", 0, what), 1);
	CHECK_STR(what, "control character U+000D");
	CHECK_INT(check1("\x1b[2J", 0, what), 0);
	CHECK_STR(what, "control character U+001B");
	CHECK_INT(check1("abc\x7f", 0, what), 3);
	CHECK_STR(what, "control character U+007F");
	CHECK_INT(check1("a\xc2\x85", 0, what), 1);	/* NEL, C1 */
	CHECK_STR(what, "control character U+0085");
	CHECK_INT(check1("a\xc2\x9b" "b", 0, what), 1);	/* CSI, C1 */
	CHECK_STR(what, "control character U+009B");
	CHECK_INT(check1("x\xe2\x80\xa8y", 0, what), 1);
	CHECK_STR(what, "line separator U+2028");
	CHECK_INT(check1("x\xe2\x80\xa9y", 0, what), 1);
	CHECK_STR(what, "paragraph separator U+2029");
	CHECK_INT(check1("ok\xff", 0, what), 2);
	CHECK_STR(what, "invalid UTF-8 (byte 0xff)");
	CHECK_INT(check1("\xc0\xaf", 0, what), 0);	/* overlong '/' */
	CHECK_INT(check1("ab\xe2\x80", 0, what), 2);	/* truncated */
	CHECK_INT(check1("\xed\xa0\x80", 0, what), 0);	/* surrogate */
	/* A NUL inside the given length is a control character too. */
	CHECK_INT(tr_text_check("a\0b", 3, 0, what, sizeof(what)), 1);
	CHECK_STR(what, "control character U+0000");
	CHECK_INT(tr_text_check("a\nb", 3, 0, NULL, 0), 1);
}

void
textw_check_multiline(void)
{
	char what[64];

	CHECK_INT(check1("line one\n\tline two\n", TR_TEXT_MULTILINE, what),
	    -1);
	CHECK_INT(check1("a\r\nb", TR_TEXT_MULTILINE, what), 1);
	CHECK_STR(what, "control character U+000D");
	CHECK_INT(check1("a\n\xe2\x80\xa8", TR_TEXT_MULTILINE, what), 2);
	CHECK_INT(check1("a\n\x1b", TR_TEXT_MULTILINE, what), 2);
}

static char *
line(const char *s)
{
	static char out[256];
	struct tr_buf b;
	struct tr_err err = TR_ERR_INIT;

	tr_buf_init(&b, 0);
	CHECK_INT(tr_text_line(&b, s, &err), 0);
	snprintf(out, sizeof(out), "%s", b.data ? (char *)b.data : "");
	tr_buf_release(&b);
	return out;
}

void
textw_line_replaces(void)
{
	CHECK_STR(line("X\n!touch PWNED\ntouch PWNED"),
	    "X !touch PWNED touch PWNED");
	CHECK_STR(line("a\r\nb\tc\vd\fe"), "a  b c d e");
	CHECK_STR(line("\x1b[2Jx\x7f"), "?[2Jx?");
	CHECK_STR(line("a\xc2\x85" "b\xc2\x9b" "c"), "a b?c");
	CHECK_STR(line("a\xe2\x80\xa8" "b\xe2\x80\xa9" "c"), "a b c");
	CHECK_STR(line("\xff\xfe ok \xc0\xaf"), "?? ok ??");
	CHECK_STR(line("\xe2\x80"), "??");
	CHECK_STR(line("Stra\xc3\x9f" "e \xe2\x82\xac 70 %"),
	    "Stra\xc3\x9f" "e \xe2\x82\xac 70 %");
	CHECK_STR(line(NULL), "");
}

void
textw_line_str_cuts_whole_characters(void)
{
	char d[8];

	/* 'a' (1) + e-acute (2) fit in 3 + NUL; the euro sign (3) does not. */
	CHECK_STR(tr_text_line_str(d, 4, "a\xc3\xa9\xe2\x82\xac"),
	    "a\xc3\xa9");
	CHECK_STR(tr_text_line_str(d, 5, "a\xc3\xa9\xe2\x82\xac"),
	    "a\xc3\xa9");
	CHECK_STR(tr_text_line_str(d, 7, "a\xc3\xa9\xe2\x82\xac"),
	    "a\xc3\xa9\xe2\x82\xac");
	CHECK_STR(tr_text_line_str(d, sizeof(d), "a\nb\x01"), "a b?");
	CHECK_STR(tr_text_line_str(d, 1, "abc"), "");
}

/* Every byte, every pair and the three-byte separators: whatever goes
 * in, what comes out passes the strictest check. */
void
textw_line_agrees_with_check(void)
{
	unsigned char in[4];
	char what[64], out[64];
	unsigned a, b;
	int bad = 0;

	for (a = 1; a < 256; a++) {
		for (b = 0; b < 256; b++) {
			in[0] = (unsigned char)a;
			in[1] = (unsigned char)b;
			in[2] = '\0';
			tr_text_line_str(out, sizeof(out), (const char *)in);
			if (check1(out, 0, what) != -1)
				bad++;
		}
	}
	CHECK_INT(bad, 0);
	CHECK_INT(check1(line("\xe2\x80\xa8\xe2\x80\xa9\xc2\x85\xc2\x80"), 0,
	    what), -1);
}

void
textw_para_wraps(void)
{
	struct tr_buf b;
	struct tr_err err = TR_ERR_INIT;
	struct tr_textw w;

	tr_buf_init(&b, 0);
	tr_textw_init(&w, &b, &err);
	tr_textw_para(&w, "# ", "%s", "The quick brown fox jumps over the "
	    "lazy dog, and then over the lazy dog again, and once more over "
	    "it.\n  indented~line");
	CHECK_INT(w.rc, 0);
	CHECK_STR((const char *)b.data,
	    "# The quick brown fox jumps over the lazy dog, and then over the "
	    "lazy dog\n"
	    "# again, and once more over it.\n"
	    "#   indented line\n");
	tr_buf_release(&b);
}

void
textw_hid_csv_comment_is_one_line_each(void)
{
	static const double th[] = { 0, 30 }, t[] = { 0.2, 0.1 },
	    u[] = { 0.001, 0.001 };
	struct tr_buf b;
	struct tr_err err = TR_ERR_INIT;
	const char *p;
	int header_seen = 0, bad = 0;

	tr_buf_init(&b, 0);
	CHECK_INT(tr_hid_sphere_csv(&b, "device: Evil\xe2\x80\xa8" "0,9,9\r"
	    "1,9,9\xc2\x85!sh\nsecond", 2, th, t, u, &err), 0);
	for (p = (const char *)b.data; p != NULL && *p != '\0';) {
		const char *nl = strchr(p, '\n');

		if (strncmp(p, "theta_deg,", 10) == 0)
			header_seen = 1;
		else if (!header_seen && strncmp(p, "# ", 2) != 0)
			bad++;
		p = nl ? nl + 1 : NULL;
	}
	CHECK_INT(bad, 0);
	CHECK_CONTAINS((const char *)b.data, "# device: Evil 0,9,9 1,9,9 !sh\n"
	    "# second\ntheta_deg,value,uncertainty\n0,0.200000,0.001000\n");
	tr_buf_release(&b);
}
