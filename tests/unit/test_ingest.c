/* test_ingest.c - the PAB-Opto, sector grid and sphere CSV readers, on
 * files written in memory.  Expected angles are worked out by hand from
 * docs/conventions.md, "From PAB-Opto files". */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/model.h"
#include "ingest/ingest.h"
#include "ingest/lex_int.h"
#include "tests/unit/test.h"

#define COS30	(0.86602540378443864676)	/* sqrt(3) / 2 */
#define COS45	(0.70710678118654752440)	/* sqrt(2) / 2 */
#define TOL	1e-12

/* Three header lines; data start on line 4. */
#define HDR	"#format: theta phi BSDF\n#intheta 30\n#inphi 0\n"

static int
pab(const char *text, enum tr_kind kind, enum tr_side side,
    struct tr_incidence *inc, struct tr_pab_info *info, struct tr_err *err)
{
	return tr_ingest_pabopto("t.pab", (const unsigned char *)text,
	    strlen(text), kind, side, inc, info, err);
}

/* Did a call fail with code, where and a message containing msg? */
static void
check_err(int line, int rc, const struct tr_err *err, int code,
    const char *where, const char *msg)
{
	if (rc != code || err->code != code)
		test_fail(__FILE__, line, "rc %d, err.code %d, expected %d "
		    "(%s: %s)", rc, err->code, code, err->where, err->msg);
	if (strcmp(err->where, where) != 0)
		test_fail(__FILE__, line, "where '%s', expected '%s' (%s)",
		    err->where, where, err->msg);
	if (strstr(err->msg, msg) == NULL)
		test_fail(__FILE__, line, "message '%s' lacks '%s'", err->msg,
		    msg);
}

/* A PAB-Opto file that must fail; out must come back released. */
static void
pab_fails(int line, const char *text, enum tr_kind kind, int code,
    const char *where, const char *msg)
{
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;
	int rc = pab(text, kind, TR_SIDE_FRONT, &inc, NULL, &err);

	check_err(line, rc, &err, code, where, msg);
	if (inc.n != 0 || inc.theta_deg != NULL || inc.value != NULL)
		test_fail(__FILE__, line, "out not released");
	tr_incidence_release(&inc);
}

#define PAB_FAILS(text, kind, code, where, msg) \
	pab_fails(__LINE__, text, kind, code, where, msg)

/* The conventions doc's example: incidence (30, 0), upphi 0, DSF, light
 * on the file's front = the manifest's front.  Step 4 adds 90 to every
 * phi; the outgoing side is the back (theta > 90), folded to 180 - theta. */
void
pab_dsf_btdf_angles(void)
{
	static const char text[] =
	    "#sample_name \"Opal acrylic 3mm\"\n"
	    "#format: theta\tphi\tDSF\n"
	    "#intheta\t30\n"
	    "#inphi\t0\n"
	    "#upphi 0\n"
	    "180.0\t0.0\t0.0905\n"
	    "150.0\t180.0\t0.1450\n"
	    "135.0\t90.0\t0.0700\n";
	struct tr_incidence inc;
	struct tr_pab_info info;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(pab(text, TR_KIND_BTDF, TR_SIDE_FRONT, &inc, &info, &err),
	    0);
	CHECK_STR(err.msg, "");
	CHECK_INT(inc.n, 3);
	CHECK_NEAR(inc.theta_in_deg, 30, TOL);
	CHECK_NEAR(inc.phi_in_deg, 90, TOL);
	CHECK(inc.source == NULL);
	CHECK(inc.theta_lo_deg == NULL);
	/* (180, 0): the back normal, theta 0; value / cos 0 */
	CHECK_NEAR(inc.theta_deg[0], 0, TOL);
	CHECK_NEAR(inc.phi_deg[0], 90, TOL);
	CHECK_NEAR(inc.value[0], 0.0905, TOL);
	/* (150, 180): straight through (30, 90 + 180) */
	CHECK_NEAR(inc.theta_deg[1], 30, TOL);
	CHECK_NEAR(inc.phi_deg[1], 270, TOL);
	CHECK_NEAR(inc.value[1], 0.1450 / COS30, TOL);
	/* (135, 90) */
	CHECK_NEAR(inc.theta_deg[2], 45, TOL);
	CHECK_NEAR(inc.phi_deg[2], 180, TOL);
	CHECK_NEAR(inc.value[2], 0.0700 / COS45, TOL);
	CHECK_INT(info.is_dsf, 1);
	CHECK_INT(info.xyz, 0);
	CHECK_NEAR(info.upphi_deg, 0, 0);
	CHECK_INT(info.file_theta_in_back, 0);
	CHECK_INT(info.file_theta_out_back, 1);
	CHECK_STR(info.sample_name, "Opal acrylic 3mm");
	tr_incidence_release(&inc);
}

/* BSDF values stay as they are; unknown keys are ignored. */
void
pab_bsdf_brdf(void)
{
	static const char text[] =
	    "#sample_name \"Opal acrylic 3mm\"\n"
	    "#format: theta phi BSDF\n"
	    "#incident_angle 30 0\n"
	    "#upphi 0\n"
	    "#colorimetry: CIE-Y\n"
	    "#datapoints_in_file: 4\n"
	    "#created at noon\n"
	    "# intheta 45\n"
	    "0.0   0.0    0.2135\n"
	    "30.0  180.0  1.9500\n"
	    "45.0  90.0   0.2010\n"
	    "60.0  270.0  0.1885\n";
	struct tr_incidence inc;
	struct tr_pab_info info;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(pab(text, TR_KIND_BRDF, TR_SIDE_FRONT, &inc, &info, &err),
	    0);
	CHECK_STR(err.msg, "");
	CHECK_INT(inc.n, 4);
	CHECK_NEAR(inc.theta_in_deg, 30, TOL);
	CHECK_NEAR(inc.phi_in_deg, 90, TOL);
	CHECK_NEAR(inc.theta_deg[0], 0, TOL);
	CHECK_NEAR(inc.value[0], 0.2135, TOL);
	/* (30, 180) is the mirror direction: (30, 90 + 180) */
	CHECK_NEAR(inc.theta_deg[1], 30, TOL);
	CHECK_NEAR(inc.phi_deg[1], 270, TOL);
	CHECK_NEAR(inc.value[1], 1.95, TOL);
	CHECK_NEAR(inc.phi_deg[2], 180, TOL);
	CHECK_NEAR(inc.theta_deg[3], 60, TOL);
	CHECK_NEAR(inc.phi_deg[3], 0, TOL);	/* 270 + 90 wraps */
	CHECK_NEAR(inc.value[3], 0.1885, TOL);
	CHECK_INT(info.is_dsf, 0);
	CHECK_INT(info.file_theta_out_back, 0);
	tr_incidence_release(&inc);
}

/* CIE-XYZ: five numbers, the value is Y.  upphi 90 leaves phi alone.
 * Normal incidence: phi_in becomes 0. */
void
pab_xyz(void)
{
	static const char text[] =
	    "#format: theta phi bsdf\n"
	    "#intheta 0\n"
	    "#inphi 45\n"
	    "#upphi 90\n"
	    "#colorimetry: CIE-XYZ\n"
	    "160 10 0.1 0.2 0.3\n"
	    "170 200 0.4 0.5 0.6\n";
	struct tr_incidence inc;
	struct tr_pab_info info;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(pab(text, TR_KIND_BTDF, TR_SIDE_FRONT, &inc, &info, &err),
	    0);
	CHECK_STR(err.msg, "");
	CHECK_INT(inc.n, 2);
	CHECK_NEAR(inc.theta_in_deg, 0, 0);
	CHECK_NEAR(inc.phi_in_deg, 0, 0);
	CHECK_NEAR(inc.theta_deg[0], 20, TOL);
	CHECK_NEAR(inc.phi_deg[0], 10, TOL);
	CHECK_NEAR(inc.value[0], 0.2, TOL);
	CHECK_NEAR(inc.theta_deg[1], 10, TOL);
	CHECK_NEAR(inc.phi_deg[1], 200, TOL);
	CHECK_NEAR(inc.value[1], 0.5, TOL);
	CHECK_INT(info.xyz, 1);
	CHECK_NEAR(info.upphi_deg, 90, 0);
	tr_incidence_release(&inc);
}

/* Step 5: the file's lit face is not the manifest's side, so X is
 * mirrored (phi -> 180 - phi) after the up rotation. */
void
pab_side_flip(void)
{
	static const char front_lit[] =
	    "#format: theta phi DSF\n#intheta 30\n#inphi 20\n#upphi 0\n"
	    "150 45 0.5\n";
	static const char back_lit[] =
	    "#format: theta phi BSDF\n#intheta 150\n#inphi 20\n"
	    "30 45 0.5\n";
	struct tr_incidence inc;
	struct tr_pab_info info;
	struct tr_err err = TR_ERR_INIT;

	/* front-lit file, manifest side back: 20+90=110 -> 70; 45+90 -> 45 */
	CHECK_INT(pab(front_lit, TR_KIND_BTDF, TR_SIDE_BACK, &inc, &info,
	    &err), 0);
	CHECK_NEAR(inc.theta_in_deg, 30, TOL);
	CHECK_NEAR(inc.phi_in_deg, 70, TOL);
	CHECK_NEAR(inc.theta_deg[0], 30, TOL);
	CHECK_NEAR(inc.phi_deg[0], 45, TOL);
	CHECK_NEAR(inc.value[0], 0.5 / COS30, TOL);
	tr_incidence_release(&inc);
	/* same file, side front: no mirror */
	CHECK_INT(pab(front_lit, TR_KIND_BTDF, TR_SIDE_FRONT, &inc, &info,
	    &err), 0);
	CHECK_NEAR(inc.phi_in_deg, 110, TOL);
	CHECK_NEAR(inc.phi_deg[0], 135, TOL);
	tr_incidence_release(&inc);
	/* back-lit file (theta_in 150), side back: no mirror */
	CHECK_INT(pab(back_lit, TR_KIND_BTDF, TR_SIDE_BACK, &inc, &info,
	    &err), 0);
	CHECK_NEAR(inc.theta_in_deg, 30, TOL);
	CHECK_NEAR(inc.phi_in_deg, 110, TOL);
	CHECK_NEAR(inc.theta_deg[0], 30, TOL);
	CHECK_NEAR(inc.phi_deg[0], 135, TOL);
	CHECK_INT(info.file_theta_in_back, 1);
	CHECK_INT(info.file_theta_out_back, 0);
	tr_incidence_release(&inc);
	/* back-lit file, side front: mirrored */
	CHECK_INT(pab(back_lit, TR_KIND_BTDF, TR_SIDE_FRONT, &inc, &info,
	    &err), 0);
	CHECK_NEAR(inc.phi_in_deg, 70, TOL);
	CHECK_NEAR(inc.phi_deg[0], 45, TOL);
	tr_incidence_release(&inc);
}

/* Tabs, CR LF, blank lines, trailing blanks; step 1 on negative thetas. */
void
pab_tabs_crlf_negative(void)
{
	static const char text[] =
	    "#format:\ttheta\tphi\tBSDF\r\n"
	    "\r\n"
	    "#incident_angle\t-30\t0\r\n"
	    "#upphi\t0\t\r\n"
	    "\t-20\t10\t0.25  \r\n"
	    "\r\n"
	    "   10 \t 0 \t 0.5\r\n"
	    "\r\n";
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;

	/* incidence (-30, 0) = (30, 180); + 90 -> 270 */
	CHECK_INT(pab(text, TR_KIND_BRDF, TR_SIDE_FRONT, &inc, NULL, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(inc.n, 2);
	CHECK_NEAR(inc.theta_in_deg, 30, TOL);
	CHECK_NEAR(inc.phi_in_deg, 270, TOL);
	/* (-20, 10) = (20, 190); + 90 -> 280 */
	CHECK_NEAR(inc.theta_deg[0], 20, TOL);
	CHECK_NEAR(inc.phi_deg[0], 280, TOL);
	CHECK_NEAR(inc.value[0], 0.25, TOL);
	CHECK_NEAR(inc.phi_deg[1], 90, TOL);
	tr_incidence_release(&inc);
}

/* theta_in 180: normal incidence on the file's back; phi_in is 0. */
void
pab_normal_incidence_back(void)
{
	static const char text[] =
	    "#format: theta phi BSDF\n#intheta 180\n#inphi 33\n"
	    "10 0 1\n";
	struct tr_incidence inc;
	struct tr_pab_info info;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(pab(text, TR_KIND_BTDF, TR_SIDE_BACK, &inc, &info, &err),
	    0);
	CHECK_NEAR(inc.theta_in_deg, 0, 0);
	CHECK_NEAR(inc.phi_in_deg, 0, 0);
	CHECK_NEAR(inc.theta_deg[0], 10, TOL);
	CHECK_NEAR(inc.phi_deg[0], 90, TOL);
	CHECK_INT(info.file_theta_in_back, 1);
	tr_incidence_release(&inc);
}

void
pab_err_nul_empty(void)
{
	static const char text[] = "#format: theta phi BSDF\n#intheta 30\n"
	    "10 2\0" "0 0.5\n";
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;
	int rc;

	rc = tr_ingest_pabopto("t.pab", (const unsigned char *)text,
	    sizeof(text) - 1, TR_KIND_BRDF, TR_SIDE_FRONT, &inc, NULL, &err);
	check_err(__LINE__, rc, &err, TR_EPARSE, "t.pab:3:5", "NUL byte");
	PAB_FAILS("", TR_KIND_BRDF, TR_EPARSE, "t.pab", "empty file");
	PAB_FAILS(HDR, TR_KIND_BRDF, TR_EPARSE, "t.pab", "no data records");
	PAB_FAILS(HDR "\n \t\n", TR_KIND_BRDF, TR_EPARSE, "t.pab",
	    "no data records");
}

void
pab_err_format(void)
{
	PAB_FAILS("#intheta 30\n10 0 1\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:2:1", "missing '#format:' header");
	PAB_FAILS("#format: theta phi XYZ\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:1:20", "unknown format 'XYZ'");
	PAB_FAILS("#format:\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:1:9",
	    "'#format:' names no format");
	PAB_FAILS("#format: theta phi DSF\n#colorimetry: CIE-Q\n",
	    TR_KIND_BRDF, TR_EPARSE, "t.pab:2:15",
	    "unknown colorimetry 'CIE-Q'");
}

void
pab_err_incidence(void)
{
	PAB_FAILS("#format: theta phi BSDF\n#inphi 0\n10 0 1\n", TR_KIND_BRDF,
	    TR_EPARSE, "t.pab:3:1", "missing incident angle header "
	    "('#intheta' or '#incident_angle')");
	/* the key must follow '#' at once, as in Radiance */
	PAB_FAILS("#format: theta phi BSDF\n# intheta 30\n10 0 1\n",
	    TR_KIND_BRDF, TR_EPARSE, "t.pab:3:1", "missing incident angle");
	PAB_FAILS("#format: theta phi BSDF\n#intheta\n", TR_KIND_BRDF,
	    TR_EPARSE, "t.pab:2:9", "missing theta_in");
	PAB_FAILS("#format: theta phi BSDF\n#intheta 30 deg\n", TR_KIND_BRDF,
	    TR_EPARSE, "t.pab:2:13", "unexpected 'deg' after '#intheta'");
	PAB_FAILS(HDR "#intheta 40\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:4:1",
	    "repeated '#intheta' header (first on line 2)");
	PAB_FAILS(HDR "#incident_angle 30 0\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:4:1", "incident angle given twice (first on line 2)");
}

void
pab_err_not_number(void)
{
	PAB_FAILS(HDR "10 0 1\n20 abc 1\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:5:4", "phi_out 'abc' is not a number");
	PAB_FAILS(HDR "nan 0 1\n", TR_KIND_BRDF, TR_ERANGE, "t.pab:4:1",
	    "theta_out 'nan' is not finite");
	PAB_FAILS(HDR "10 0 inf\n", TR_KIND_BRDF, TR_ERANGE, "t.pab:4:6",
	    "value 'inf' is not finite");
	PAB_FAILS(HDR "10 0 0x1p3\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:4:6",
	    "value '0x1p3' is not a number");
	PAB_FAILS("#format: theta phi DSF\n#intheta x\n", TR_KIND_BRDF,
	    TR_EPARSE, "t.pab:2:10", "theta_in 'x' is not a number");
	PAB_FAILS("#format: theta phi DSF\n#intheta 30\n#upphi NaN\n",
	    TR_KIND_BRDF, TR_ERANGE, "t.pab:3:8", "upphi 'NaN' is not finite");
	PAB_FAILS("#format: theta phi DSF\n#intheta 30\n#colorimetry: "
	    "CIE-XYZ\n10 0 1 inf 1\n", TR_KIND_BRDF, TR_ERANGE, "t.pab:4:8",
	    "Y 'inf' is not finite");
}

void
pab_err_angle_range(void)
{
	PAB_FAILS(HDR "200 0 1\n", TR_KIND_BRDF, TR_ERANGE, "t.pab:4:1",
	    "theta_out '200' is out of range (-180 to 180)");
	PAB_FAILS(HDR "10 800 1\n", TR_KIND_BRDF, TR_ERANGE, "t.pab:4:4",
	    "phi_out '800' is out of range (-360 to 720)");
	PAB_FAILS("#format: theta phi DSF\n#intheta 181\n", TR_KIND_BRDF,
	    TR_ERANGE, "t.pab:2:10", "theta_in '181' is out of range");
	PAB_FAILS("#format: theta phi DSF\n#intheta 10\n#inphi -400\n",
	    TR_KIND_BRDF, TR_ERANGE, "t.pab:3:8", "phi_in '-400' is out of "
	    "range");
}

void
pab_err_theta_90(void)
{
	PAB_FAILS("#format: theta phi DSF\n#intheta 90\n10 0 1\n",
	    TR_KIND_BRDF, TR_ERANGE, "t.pab:2:10", "theta_in '90' is exactly "
	    "90");
	PAB_FAILS("#format: theta phi DSF\n#incident_angle -90 0\n10 0 1\n",
	    TR_KIND_BRDF, TR_ERANGE, "t.pab:2:17", "theta_in '-90' is "
	    "exactly 90");
	PAB_FAILS(HDR "10 0 1\n90 0 1\n", TR_KIND_BRDF, TR_ERANGE,
	    "t.pab:5:1", "theta_out '90' is exactly 90");
	PAB_FAILS(HDR "-90.0 0 1\n", TR_KIND_BRDF, TR_ERANGE, "t.pab:4:1",
	    "theta_out '-90.0' is exactly 90");
}

void
pab_err_sides_and_kind(void)
{
	PAB_FAILS(HDR "150 0 1\n30 0 1\n", TR_KIND_BTDF, TR_EPARSE,
	    "t.pab:5:1", "outgoing directions on both sides (theta_out < 90 "
	    "here, > 90 on line 4)");
	PAB_FAILS(HDR "30 0 1\n", TR_KIND_BTDF, TR_EPARSE, "t.pab:4:1",
	    "make this a 'brdf', not a 'btdf'");
	PAB_FAILS(HDR "150 0 1\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:4:1",
	    "make this a 'btdf', not a 'brdf'");
	/* light on the file's back: 30 is then the opposite side */
	PAB_FAILS("#format: theta phi DSF\n#intheta 150\n150 0 1\n",
	    TR_KIND_BTDF, TR_EPARSE, "t.pab:3:1", "not a 'btdf'");
}

void
pab_err_truncated(void)
{
	PAB_FAILS(HDR "10 0 1\n20 0\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:5:1",
	    "truncated record: 2 of 3 numbers");
	PAB_FAILS(HDR "10 0 1 20\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:4:8",
	    "truncated record: 1 of 3 numbers");
	PAB_FAILS("#format: theta phi DSF\n#intheta 30\n#colorimetry: "
	    "CIE-XYZ\n10 0 1\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:4:1",
	    "truncated record: 3 of 5 numbers");
	/* a stray word is a bad number before it is a short record */
	PAB_FAILS(HDR "10 0 1\nend\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:5:1",
	    "theta_out 'end' is not a number");
}

/* Whole records may share a line. */
void
pab_two_records_on_a_line(void)
{
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(pab(HDR "10 0 1 20 0 2\n", TR_KIND_BRDF, TR_SIDE_FRONT,
	    &inc, NULL, &err), 0);
	CHECK_INT(inc.n, 2);
	CHECK_NEAR(inc.theta_deg[1], 20, TOL);
	CHECK_NEAR(inc.value[1], 2, TOL);
	tr_incidence_release(&inc);
}

void
pab_err_values(void)
{
	PAB_FAILS(HDR "10 0 -0.5\n", TR_KIND_BRDF, TR_ERANGE, "t.pab:4:6",
	    "value '-0.5' is negative");
	PAB_FAILS(HDR "10 0 2e7\n", TR_KIND_BRDF, TR_ERANGE, "t.pab:4:6",
	    "value '2e7' is above 1e7");
	/* DSF near grazing: 5 / cos(89.9999999) is about 2.9e9 */
	PAB_FAILS("#format: theta phi DSF\n#intheta 30\n90.0000001 0 5\n",
	    TR_KIND_BTDF, TR_ERANGE, "t.pab:3:1", "(dsf / cos theta_out) is "
	    "above 1e7");
}

void
pab_err_duplicate(void)
{
	PAB_FAILS(HDR "10 0 1\n20 0 1\n10 360 1\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:6:1", "duplicate outgoing direction (same as line 4)");
	/* (-10, 180) is (10, 0) after step 1 */
	PAB_FAILS(HDR "10 0 1\n-10 180 2\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:5:1", "same as line 4");
	/* within 1e-9 degree, on either side of the 0/360 seam */
	PAB_FAILS(HDR "10 0.0000000001 1\n10 0 1\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:5:1", "same as line 4");
	/* file phi 270 is registry phi 0 (step 4) */
	PAB_FAILS(HDR "10 270 1\n20 0 1\n10 269.9999999999 1\n", TR_KIND_BRDF,
	    TR_EPARSE, "t.pab:6:1", "same as line 4");
	PAB_FAILS(HDR "10.0000000005 5 1\n10 5 1\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:5:1", "same as line 4");
}

void
pab_near_is_not_duplicate(void)
{
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(pab(HDR "10 0 1\n10 0.00001 1\n10 359.99999 1\n"
	    "10.00001 0 1\n", TR_KIND_BRDF, TR_SIDE_FRONT, &inc, NULL, &err),
	    0);
	CHECK_STR(err.msg, "");
	CHECK_INT(inc.n, 4);
	tr_incidence_release(&inc);
}

void
pab_err_header_after_data(void)
{
	PAB_FAILS(HDR "10 0 1\n#upphi 90\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:5:1", "header line after the data (data start on line 4)");
	PAB_FAILS(HDR "#datapoints_in_file: 3\n10 0 1\n20 0 1\n",
	    TR_KIND_BRDF, TR_EPARSE, "t.pab:4:1",
	    "'#datapoints_in_file:' says 3, the file has 2 records");
	PAB_FAILS(HDR "#datapoints_in_file: many\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:4:22", "datapoints_in_file 'many' is not an integer");
	PAB_FAILS(HDR "#upphi 0\n#upphi 90\n", TR_KIND_BRDF, TR_EPARSE,
	    "t.pab:5:1", "repeated '#upphi' header (first on line 4)");
}

static char *
big_file(size_t records, size_t *len)
{
	size_t cap = 64 + records * 32, n, i;
	char *s = malloc(cap);

	if (s == NULL)
		return NULL;
	n = (size_t)snprintf(s, cap, "%s", HDR);
	for (i = 0; i < records; i++)	/* rings of 100 azimuths */
		n += (size_t)snprintf(s + n, cap - n, "%.2f %.2f 0.5\n",
		    1 + (double)(i / 100) * 0.04, (double)(i % 100) * 3.6);
	*len = n;
	return s;
}

/* TR_MAX_SAMPLES records pass (and the duplicate check is fast); one
 * more is too many. */
void
pab_record_cap(void)
{
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;
	size_t len;
	char *s = big_file(TR_MAX_SAMPLES + 1, &len), *nl;
	int rc;

	CHECK(s != NULL);
	if (s == NULL)
		return;
	rc = tr_ingest_pabopto("t.pab", (unsigned char *)s, len, TR_KIND_BRDF,
	    TR_SIDE_FRONT, &inc, NULL, &err);
	check_err(__LINE__, rc, &err, TR_ETOOBIG, "t.pab:200004:1",
	    "more than 200000 records");
	nl = s + len - 1;		/* drop the last record */
	while (nl[-1] != '\n')
		nl--;
	rc = tr_ingest_pabopto("t.pab", (unsigned char *)s, (size_t)(nl - s),
	    TR_KIND_BRDF, TR_SIDE_FRONT, &inc, NULL, &err);
	CHECK_INT(rc, 0);
	CHECK_INT(inc.n, TR_MAX_SAMPLES);
	tr_incidence_release(&inc);
	free(s);
}

void
pab_err_size_caps(void)
{
	char line[5200];
	unsigned char *big;
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;
	int rc;

	snprintf(line, sizeof(line), "%s10 0 1%5000s\n", HDR, "");
	PAB_FAILS(line, TR_KIND_BRDF, TR_ETOOBIG, "t.pab:4:4097",
	    "line is longer than 4096 bytes");
	/* one byte over the file cap, never read */
	if ((big = malloc(TR_MAX_FILE_BYTES + 1)) == NULL)
		return;
	memset(big, ' ', TR_MAX_FILE_BYTES + 1);
	rc = tr_ingest_pabopto("t.pab", big, TR_MAX_FILE_BYTES + 1,
	    TR_KIND_BRDF, TR_SIDE_FRONT, &inc, NULL, &err);
	check_err(__LINE__, rc, &err, TR_ETOOBIG, "t.pab", "above the cap");
	free(big);
}

void
pab_err_sample_name(void)
{
	char text[400];

	memcpy(text, "#sample_name \"", 14);
	memset(text + 14, 'a', 300);
	memcpy(text + 314, "\"\n", 3);
	PAB_FAILS(text, TR_KIND_BRDF, TR_ETOOBIG, "t.pab:1:15",
	    "sample name is longer than 255 bytes");
}

/* A byte order mark is skipped; control characters are not echoed. */
void
pab_bom_and_control_chars(void)
{
	struct tr_incidence inc;
	struct tr_err err = TR_ERR_INIT;

	CHECK_INT(pab("\xef\xbb\xbf" HDR "10 0 1\n", TR_KIND_BRDF,
	    TR_SIDE_FRONT, &inc, NULL, &err), 0);
	CHECK_INT(inc.n, 1);
	tr_incidence_release(&inc);
	PAB_FAILS(HDR "10 0 1\x1b[2J\n", TR_KIND_BRDF, TR_EPARSE, "t.pab:4:6",
	    "value '1?[2J' is not a number");
}

/* Sector grids. */

#define SG_HDR	"theta_in_deg,phi_in_deg,theta_lo_deg,theta_hi_deg," \
		"phi_lo_deg,phi_hi_deg,bsdf\n"

static void
set_init(struct tr_gonio_set *set)
{
	memset(set, 0, sizeof(*set));
	tr_provenance_init(&set->prov);
}

static int
sector(const char *text, struct tr_gonio_set *set, struct tr_err *err)
{
	return tr_ingest_sector_grid("t.csv", (const unsigned char *)text,
	    strlen(text), TR_KIND_BTDF, set, err);
}

static void
sector_fails(int line, const char *text, int code, const char *where,
    const char *msg)
{
	struct tr_gonio_set set;
	struct tr_err err = TR_ERR_INIT;

	set_init(&set);
	check_err(line, sector(text, &set, &err), &err, code, where, msg);
	if (set.n_inc != 0 || set.inc != NULL)
		test_fail(__FILE__, line, "set changed");
	tr_gonio_set_release(&set);
}

#define SECTOR_FAILS(text, code, where, msg) \
	sector_fails(__LINE__, text, code, where, msg)

void
sector_good(void)
{
	static const char text[] =
	    "# a sector grid\n"
	    " theta_in_deg , phi_in_deg,theta_lo_deg,theta_hi_deg,phi_lo_deg,"
	    "phi_hi_deg,bsdf\r\n"
	    "0,0,0,15,0,360,0.0764\r\n"
	    "0,0,15,30,350,370,0.0760\n"
	    "   # comments may come anywhere\n"
	    "\n"
	    "0,0,15,30,10,350,0.0700\n"
	    "30, 0, 0, 15, 0, 360, 0.061\n"
	    "30,0,15,90,0,180,0.05\n"
	    "30,0,15,90,180,360,0.04\n";
	struct tr_gonio_set set;
	struct tr_incidence *a, *b;
	struct tr_err err = TR_ERR_INIT;

	set_init(&set);
	CHECK_INT(sector(text, &set, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(set.n_inc, 2);
	CHECK_INT(set.layout, TR_LAYOUT_SECTORS);
	if (set.n_inc != 2)
		return;
	a = &set.inc[0];
	b = &set.inc[1];
	CHECK_INT(a->n, 3);
	CHECK_NEAR(a->theta_in_deg, 0, 0);
	CHECK_NEAR(a->phi_in_deg, 0, 0);
	CHECK_NEAR(a->theta_deg[0], 7.5, TOL);
	CHECK_NEAR(a->phi_deg[0], 180, TOL);
	CHECK_NEAR(a->theta_deg[1], 22.5, TOL);
	CHECK_NEAR(a->phi_deg[1], 0, TOL);	/* (350 + 370) / 2 wraps */
	CHECK_NEAR(a->phi_lo_deg[1], 350, 0);
	CHECK_NEAR(a->phi_hi_deg[1], 370, 0);
	CHECK_NEAR(a->phi_deg[2], 180, TOL);
	CHECK_NEAR(a->value[1], 0.0760, 0);
	CHECK_NEAR(a->theta_lo_deg[2], 15, 0);
	CHECK_NEAR(a->theta_hi_deg[2], 30, 0);
	CHECK(a->source == NULL);
	CHECK_INT(b->n, 3);
	CHECK_NEAR(b->theta_in_deg, 30, 0);
	CHECK_NEAR(b->theta_deg[1], 52.5, TOL);
	CHECK_NEAR(b->phi_deg[1], 90, TOL);
	CHECK_NEAR(b->phi_deg[2], 270, TOL);
	CHECK_NEAR(b->value[2], 0.04, 0);
	tr_gonio_set_release(&set);
}

/* A second file adds to the set; normal incidence ignores phi_in. */
void
sector_appends(void)
{
	struct tr_gonio_set set;
	struct tr_err err = TR_ERR_INIT;

	set_init(&set);
	CHECK_INT(sector(SG_HDR "10,0,0,90,0,360,0.1\n", &set, &err), 0);
	CHECK_INT(sector(SG_HDR "0,0,0,15,0,360,0.1\n"
	    "0,45,15,90,0,360,0.2\n", &set, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(set.n_inc, 2);
	if (set.n_inc == 2) {
		CHECK_NEAR(set.inc[0].theta_in_deg, 10, 0);
		CHECK_INT(set.inc[1].n, 2);
		CHECK_NEAR(set.inc[1].phi_in_deg, 0, 0);
	}
	tr_gonio_set_release(&set);
	set_init(&set);
	set.n_inc = 1;			/* a points set refuses sectors */
	CHECK_INT(sector(SG_HDR "10,0,0,90,0,360,0.1\n", &set, &err),
	    TR_EUSAGE);
	set.n_inc = 0;
	tr_gonio_set_release(&set);
}

void
sector_err_overlap(void)
{
	struct tr_gonio_set set;
	struct tr_err err = TR_ERR_INIT;

	SECTOR_FAILS(SG_HDR "0,0,15,30,0,20,1\n0,0,15,30,10,40,1\n",
	    TR_EPARSE, "t.csv:3:5", "sector overlaps the sector on line 2");
	/* a polar cap overlaps everything in its theta range */
	SECTOR_FAILS(SG_HDR "0,0,10,20,100,120,1\n0,0,0,15,0,360,1\n",
	    TR_EPARSE, "t.csv:3:5", "overlaps the sector on line 2");
	/* 350..370 covers 0..10 */
	SECTOR_FAILS(SG_HDR "0,0,15,30,5,20,1\n0,0,15,30,100,200,1\n"
	    "0,0,15,30,350,370,1\n", TR_EPARSE, "t.csv:4:5",
	    "overlaps the sector on line 2");
	/* across rings with different theta bounds */
	SECTOR_FAILS(SG_HDR "0,0,0,20,0,90,1\n0,0,10,30,45,100,1\n",
	    TR_EPARSE, "t.csv:3:5", "overlaps the sector on line 2");
	SECTOR_FAILS(SG_HDR "0,0,15,30,0,20,1\n0,0,15,30,0,20,1\n",
	    TR_EPARSE, "t.csv:3:5", "overlaps the sector on line 2");
	/* touching edges do not overlap */
	set_init(&set);
	CHECK_INT(sector(SG_HDR "0,0,15,30,0,20,1\n0,0,15,30,20,40,1\n"
	    "0,0,30,45,0,20,1\n0,0,0,20,340,360,1\n0,0,20,30,40,360,1\n"
	    "0,0,10,15,0,340,1\n", &set, &err), 0);
	CHECK_STR(err.msg, "");
	tr_gonio_set_release(&set);
}

void
sector_err_reappearing(void)
{
	SECTOR_FAILS(SG_HDR "0,0,0,90,0,360,1\n30,0,0,90,0,360,1\n"
	    "0,0,0,90,0,360,1\n", TR_EPARSE, "t.csv:4:1",
	    "incidence (0, 0) reappears after another block (its block "
	    "starts on line 2)");
}

void
sector_err_bounds(void)
{
	SECTOR_FAILS(SG_HDR "90,0,0,15,0,360,1\n", TR_ERANGE, "t.csv:2:1",
	    "theta_in_deg '90' must be below 90");
	SECTOR_FAILS(SG_HDR "10,360,0,15,0,360,1\n", TR_ERANGE, "t.csv:2:4",
	    "phi_in_deg '360' must be below 360");
	SECTOR_FAILS(SG_HDR "10,-1,0,15,0,360,1\n", TR_ERANGE, "t.csv:2:4",
	    "phi_in_deg '-1' is out of range (0 to 360)");
	SECTOR_FAILS(SG_HDR "10,0,15,15,0,360,1\n", TR_ERANGE, "t.csv:2:9",
	    "theta_hi_deg '15' must be above theta_lo_deg (15)");
	SECTOR_FAILS(SG_HDR "10,0,15,95,0,360,1\n", TR_ERANGE, "t.csv:2:9",
	    "theta_hi_deg '95' is out of range (0 to 90)");
	SECTOR_FAILS(SG_HDR "10,0,0,15,360,400,1\n", TR_ERANGE, "t.csv:2:11",
	    "phi_lo_deg '360' must be below 360");
	SECTOR_FAILS(SG_HDR "10,0,0,15,20,20,1\n", TR_ERANGE, "t.csv:2:14",
	    "phi_hi_deg '20' must be above phi_lo_deg (20)");
	SECTOR_FAILS(SG_HDR "10,0,0,15,20,381,1\n", TR_ERANGE, "t.csv:2:14",
	    "phi_hi_deg '381' must be at most phi_lo_deg + 360 (380)");
	SECTOR_FAILS(SG_HDR "10,0,0,15,20,30,-1\n", TR_ERANGE, "t.csv:2:17",
	    "bsdf '-1' is out of range");
	SECTOR_FAILS(SG_HDR "10,0,0,15,20,30,2e7\n", TR_ERANGE, "t.csv:2:17",
	    "bsdf '2e7' is out of range");
}

void
sector_err_syntax(void)
{
	SECTOR_FAILS("theta_in,phi_in_deg,theta_lo_deg,theta_hi_deg,"
	    "phi_lo_deg,phi_hi_deg,bsdf\n", TR_EPARSE, "t.csv:1:1",
	    "bad header: field 1 is 'theta_in', expected 'theta_in_deg' "
	    "(expected 'theta_in_deg,phi_in_deg,theta_lo_deg,theta_hi_deg,"
	    "phi_lo_deg,phi_hi_deg,bsdf'; case does not matter)");
	SECTOR_FAILS("0,0,0,15,0,360,0.0764\n", TR_EPARSE, "t.csv:1:1",
	    "no header: the first line holds numbers; the file must start "
	    "with the header 'theta_in_deg,phi_in_deg,");
	SECTOR_FAILS("theta_in_deg,phi_in_deg\n", TR_EPARSE, "t.csv:1:14",
	    "bad header: field 3 'theta_lo_deg' is missing; field 4 "
	    "'theta_hi_deg' is missing; field 5 'phi_lo_deg' is missing; "
	    "field 6 'phi_hi_deg' is missing; field 7 'bsdf' is missing");
	SECTOR_FAILS(SG_HDR "10,0,0,15,20,30\n", TR_EPARSE, "t.csv:2:16",
	    "row has 6 fields, expected 7");
	SECTOR_FAILS(SG_HDR "10,0,0,15,20,30,1,2\n", TR_EPARSE, "t.csv:2:19",
	    "row has 8 fields, expected 7");
	SECTOR_FAILS(SG_HDR "10,0,0,15,20,30, \n", TR_EPARSE, "t.csv:2:18",
	    "empty field 'bsdf'");
	SECTOR_FAILS(SG_HDR "10,0,0,15,nan,30,1\n", TR_ERANGE, "t.csv:2:11",
	    "phi_lo_deg 'nan' is not finite");
	SECTOR_FAILS(SG_HDR "10,0,0,1 5,20,30,1\n", TR_EPARSE, "t.csv:2:8",
	    "theta_hi_deg '1 5' is not a number");
	SECTOR_FAILS("", TR_EPARSE, "t.csv", "empty file");
	SECTOR_FAILS("# nothing\n\n", TR_EPARSE, "t.csv",
	    "no header and no data rows");
	SECTOR_FAILS(SG_HDR "# no rows\n", TR_EPARSE, "t.csv", "no data rows");
}

/* Spreadsheets put a UTF-8 byte order mark in front of CSV files. */
void
sector_bom(void)
{
	struct tr_gonio_set set;
	struct tr_err err = TR_ERR_INIT;

	set_init(&set);
	CHECK_INT(sector("\xef\xbb\xbf" SG_HDR "10,0,0,90,0,360,0.1\n", &set,
	    &err), 0);
	CHECK_INT(set.n_inc, 1);
	tr_gonio_set_release(&set);
}

/* Sphere curves. */

static int
sphere(const char *text, double rel, struct tr_sphere_curve *c,
    struct tr_err *err)
{
	return tr_ingest_sphere_csv("s.csv", (const unsigned char *)text,
	    strlen(text), rel, c, err);
}

static void
curve_init(struct tr_sphere_curve *c)
{
	memset(c, 0, sizeof(*c));
	tr_provenance_init(&c->prov);
	c->quantity = TR_Q_REFLECTANCE;
}

static void
sphere_fails(int line, const char *text, double rel, int code,
    const char *where, const char *msg)
{
	struct tr_sphere_curve c;
	struct tr_err err = TR_ERR_INIT;

	curve_init(&c);
	check_err(line, sphere(text, rel, &c, &err), &err, code, where, msg);
	if (c.n != 0 || c.theta_deg != NULL)
		test_fail(__FILE__, line, "curve changed");
	tr_sphere_curve_release(&c);
}

#define SPHERE_FAILS(text, rel, code, where, msg) \
	sphere_fails(__LINE__, text, rel, code, where, msg)

void
sphere_good_uncertainty(void)
{
	static const char text[] =
	    "# sphere, sample A\n"
	    "theta_deg , value , uncertainty\n"
	    "0,0.82,0.01\n"
	    "\n"
	    "30,0.80,0.012\r\n"
	    "60, 0.70 ,0.015\n"
	    "# near grazing\n"
	    "85,0.30,0.02";
	struct tr_sphere_curve c;
	struct tr_err err = TR_ERR_INIT;

	curve_init(&c);
	c.prov.lab = tr_strdup("lab");
	c.format = tr_strdup("csv");
	CHECK_INT(sphere(text, -1, &c, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(c.n, 4);
	CHECK_INT(c.quantity, TR_Q_TRANSMITTANCE);
	CHECK_STR(c.prov.lab, "lab");
	CHECK_STR(c.format, "csv");
	if (c.n == 4) {
		CHECK_NEAR(c.theta_deg[1], 30, 0);
		CHECK_NEAR(c.value[2], 0.70, 0);
		CHECK_NEAR(c.uncertainty[2], 0.015, 0);
		CHECK_NEAR(c.theta_deg[3], 85, 0);
		CHECK_NEAR(c.uncertainty[3], 0.02, 0);
	}
	tr_sphere_curve_release(&c);
}

void
sphere_good_default_uncertainty(void)
{
	struct tr_sphere_curve c;
	struct tr_err err = TR_ERR_INIT;

	curve_init(&c);
	CHECK_INT(sphere("\xef\xbb\xbftheta_deg,value\r\n0,0.8\r\n45,0.5\r\n",
	    0.05, &c, &err), 0);
	CHECK_STR(err.msg, "");
	CHECK_INT(c.n, 2);
	if (c.n == 2) {
		CHECK_NEAR(c.uncertainty[0], 0.04, TOL);
		CHECK_NEAR(c.uncertainty[1], 0.025, TOL);
	}
	tr_sphere_curve_release(&c);
}

/* Header names are compared without regard to case. */
void
sphere_header_any_case(void)
{
	struct tr_sphere_curve c;
	struct tr_err err = TR_ERR_INIT;

	curve_init(&c);
	CHECK_INT(sphere("Theta_deg,VALUE,Uncertainty\n0,0.24,0.01\n"
	    "30,0.2,0.01\n", -1, &c, &err), 0);
	CHECK_INT(c.n, 2);
	if (c.n == 2)
		CHECK_NEAR(c.value[1], 0.2, 0);
	tr_sphere_curve_release(&c);
}

void
sphere_err_no_uncertainty(void)
{
	SPHERE_FAILS("theta_deg,value\n0,0.8\n", -1, TR_EPARSE, "s.csv:1:1",
	    "no 'uncertainty' column and no relative_uncertainty in the "
	    "provenance");
}

void
sphere_err_order(void)
{
	SPHERE_FAILS("theta_deg,value\n0,0.8\n30,0.7\n30,0.6\n", 0.1,
	    TR_EPARSE, "s.csv:4:1", "theta_deg '30' is not above the "
	    "previous value 30 (line 3)");
	SPHERE_FAILS("theta_deg,value\n0,0.8\n# x\n30,0.7\n 20,0.6\n", 0.1,
	    TR_EPARSE, "s.csv:5:2", "theta_deg '20' is not above the "
	    "previous value 30 (line 4)");
}

void
sphere_err_ranges(void)
{
	SPHERE_FAILS("theta_deg,value\n91,0.8\n", 0.1, TR_ERANGE, "s.csv:2:1",
	    "theta_deg '91' is out of range (0 to 90)");
	SPHERE_FAILS("theta_deg,value\n0,1.5\n", 0.1, TR_ERANGE, "s.csv:2:3",
	    "value '1.5' is out of range (0 to 1)");
	SPHERE_FAILS("theta_deg,value\n0,24\n", 0.1, TR_ERANGE, "s.csv:2:3",
	    "value '24' is out of range (0 to 1): percent? (the values are "
	    "fractions: 24 % is 0.24)");
	SPHERE_FAILS("theta_deg,value\n0,-0.1\n", 0.1, TR_ERANGE, "s.csv:2:3",
	    "value '-0.1' is out of range");
	SPHERE_FAILS("theta_deg,value,uncertainty\n0,0.5,2\n", -1, TR_ERANGE,
	    "s.csv:2:7", "uncertainty '2' is out of range (0 to 1)");
	SPHERE_FAILS("theta_deg,value\n0,NAN\n", 0.1, TR_ERANGE, "s.csv:2:3",
	    "value 'NAN' is not finite");
	SPHERE_FAILS("theta_deg,value\n-inf,0.5\n", 0.1, TR_ERANGE,
	    "s.csv:2:1", "theta_deg '-inf' is not finite");
}

void
sphere_err_syntax(void)
{
	static const char nul[] = "theta_deg,value\n0,0.\0005\n";
	struct tr_sphere_curve c;
	struct tr_err err = TR_ERR_INIT;
	char *many;
	size_t n, i;

	SPHERE_FAILS("theta,value\n", 0.1, TR_EPARSE, "s.csv:1:1",
	    "bad header: field 1 is 'theta', expected 'theta_deg' (expected "
	    "'theta_deg,value'; case does not matter)");
	SPHERE_FAILS("theta_deg,value,uncertainty,note\n", 0.1, TR_EPARSE,
	    "s.csv:1:29", "bad header: field 4 'note' is one too many "
	    "(expected 'theta_deg,value,uncertainty'");
	/* Three wrong fields, one message (a manufacturer's first try). */
	SPHERE_FAILS("angle,T,unc\n0,0.24,0.01\n", 0.1, TR_EPARSE,
	    "s.csv:1:1", "bad header: field 1 is 'angle', expected "
	    "'theta_deg'; field 2 is 'T', expected 'value'; field 3 is 'unc', "
	    "expected 'uncertainty' (expected 'theta_deg,value,uncertainty'");
	SPHERE_FAILS("theta_deg\n0\n", 0.1, TR_EPARSE, "s.csv:1:1",
	    "bad header: field 2 'value' is missing; field 3 'uncertainty' is "
	    "missing");
	/* More fields than the reader keeps (it keeps 4): named, counted. */
	SPHERE_FAILS("theta_deg,value,uncertainty,a,b,c,d,e\n", 0.1,
	    TR_EPARSE, "s.csv:1:29", "bad header: field 4 'a' is one too many "
	    "(the line has 8 fields, 5 too many) (expected");
	/* No header at all: the first line is data. */
	SPHERE_FAILS("0,0.24,0.01\n15,0.23,0.01\n", 0.1, TR_EPARSE,
	    "s.csv:1:1", "no header: the first line holds numbers; the file "
	    "must start with the header 'theta_deg,value,uncertainty'");
	SPHERE_FAILS("theta_deg,value,sigma\n", 0.1, TR_EPARSE, "s.csv:1:17",
	    "bad header: field 3 is 'sigma', expected 'uncertainty'");
	SPHERE_FAILS("theta_deg,value,uncertainty\n0,0.5\n", 0.1, TR_EPARSE,
	    "s.csv:2:6", "row has 2 fields, expected 3");
	SPHERE_FAILS("theta_deg,value\n0,0.5,0.1\n", 0.1, TR_EPARSE,
	    "s.csv:2:7", "row has 3 fields, expected 2");
	SPHERE_FAILS("theta_deg,value\n,0.5\n", 0.1, TR_EPARSE, "s.csv:2:1",
	    "empty field 'theta_deg'");
	SPHERE_FAILS("", 0.1, TR_EPARSE, "s.csv", "empty file");
	SPHERE_FAILS("theta_deg,value\n", 0.1, TR_EPARSE, "s.csv",
	    "no data rows");
	curve_init(&c);
	check_err(__LINE__, tr_ingest_sphere_csv("s.csv",
	    (const unsigned char *)nul, sizeof(nul) - 1, 0.1, &c, &err), &err,
	    TR_EPARSE, "s.csv:2:5", "NUL byte");
	/* one row more than TR_MAX_SPHERE_POINTS */
	if ((many = malloc(32 * (TR_MAX_SPHERE_POINTS + 2))) == NULL)
		return;
	n = (size_t)snprintf(many, 32, "theta_deg,value\n");
	for (i = 0; i <= TR_MAX_SPHERE_POINTS; i++)
		n += (size_t)snprintf(many + n, 32, "%.3f,0.5\n",
		    (double)i * 0.05);
	check_err(__LINE__, tr_ingest_sphere_csv("s.csv",
	    (unsigned char *)many, n, 0.1, &c, &err), &err, TR_ETOOBIG,
	    "s.csv:1002:1", "more than 1000 rows");
	CHECK_INT(c.n, 0);
	free(many);
}

/* The lexer's line copy turns every control byte but tab into '?' (the
 * rule written out here byte by byte), wherever it falls in the eight
 * byte words the copy looks at, and keeps tab, DEL's neighbours and
 * bytes above 0x7f; CR LF ends lose the CR. */
void
lex_line_controls_at_every_place(void)
{
	static const unsigned char bytes[] = { 0x01, 0x08, 0x09, 0x0b, 0x1b,
	    0x1f, 0x20, 0x7e, 0x7f, 0x80, 0xc3, 0xff };
	struct tr_ingest__lex *lx = malloc(sizeof(*lx));
	struct tr_err err = TR_ERR_INIT;
	unsigned char line[40];
	char want[40];
	size_t len, k, b;
	int crlf;

	CHECK(lx != NULL);
	if (lx == NULL)
		return;
	for (len = 1; len <= 25; len++)
	for (k = 0; k < len; k++)
	for (b = 0; b < sizeof(bytes); b++)
	for (crlf = 0; crlf < 2; crlf++) {
		size_t i, n = len;

		for (i = 0; i < len; i++)
			line[i] = (unsigned char)('a' + i % 26);
		line[k] = bytes[b];
		if (crlf)
			line[n++] = '\r';
		line[n++] = '\n';
		for (i = 0; i < len; i++)
			want[i] = (line[i] < 0x20 && line[i] != '\t') ||
			    line[i] == 0x7f ? '?' : (char)line[i];
		want[len] = '\0';
		CHECK_INT(tr_ingest__lex_init(lx, "t", line, n, &err), 0);
		CHECK_INT(tr_ingest__lex_next(lx, &err), 1);
		if (strcmp(lx->buf, want) != 0 || lx->n != strlen(want)) {
			CHECK_STR(lx->buf, want);
			goto done;
		}
	}
done:
	free(lx);
}
