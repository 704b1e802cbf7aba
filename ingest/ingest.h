/* ingest.h - readers: files in, data-model structs out.  Never touches
 * the database.  Every reader works on a buffer in memory (so that it can
 * be fuzzed), caps its input, rejects NUL bytes, NaN, inf and values out
 * of range, and names file:line:col in every error. */
#ifndef TR_INGEST_INGEST_H
#define TR_INGEST_INGEST_H

#include <stddef.h>

#include "common/err.h"
#include "common/model.h"

/* What a PAB-Opto file said about itself, kept for provenance. */
struct tr_pab_info {
	int	is_dsf;			/* #format: ... DSF (else BSDF) */
	int	xyz;			/* #colorimetry: CIE-XYZ */
	double	upphi_deg;		/* #upphi, 0 when absent */
	int	file_theta_in_back;	/* file had theta_in > 90 */
	int	file_theta_out_back;	/* file had theta_out > 90 */
	char	sample_name[256];
};

/* Parse one PAB-Opto file (one incident direction) of len bytes at data
 * (name is used in messages).  kind and side come from the manifest and
 * are checked against the file: a btdf file must scatter into the
 * hemisphere opposite its incidence, a brdf file into the same one.
 * Values are converted to BSDF (DSF / cos theta_out) and all angles to
 * the registry convention (docs/conventions.md).  *out is zeroed on
 * entry (it must not hold arrays); on success it owns its arrays (free
 * with tr_incidence_release) and out->source is NULL.  info may be NULL;
 * it is filled only on success.  Returns 0 or a negative TR_E* code with
 * err filled in. */
int	tr_ingest_pabopto(const char *name, const unsigned char *data,
	    size_t len, enum tr_kind kind, enum tr_side side,
	    struct tr_incidence *out, struct tr_pab_info *info,
	    struct tr_err *err);

/* Parse a sector grid file (docs/formats.md, "sector grid"): one or more
 * incidences, each a set of non-overlapping sectors with their bounds and
 * sector-averaged BSDF.  Incidences are appended to set->inc (set->layout
 * becomes TR_LAYOUT_SECTORS); a set that already holds scattered points
 * is refused (TR_EUSAGE).  kind must be a valid kind; the file does not
 * say which it is.  On error set is unchanged. */
int	tr_ingest_sector_grid(const char *name, const unsigned char *data,
	    size_t len, enum tr_kind kind, struct tr_gonio_set *set,
	    struct tr_err *err);

/* Parse an LBNL/WINDOW BSDF XML file (docs/formats.md, "BSDF XML") of len
 * bytes at data (name is used in messages) with libxml2: no network, no
 * DTD, no entities (a DOCTYPE is refused).  Reads the Klems matrices
 * (LBNL/Klems Full, Half or Quarter; AngleBasis definitions must agree
 * with the standard ones) of the first Layer's WavelengthData whose
 * Wavelength is wavelength, case-insensitively; when NULL, "Visible", or
 * if the file has no Visible matrix "Solar", else its first band with a
 * matrix (the sets' orientation note says so).  Each direction
 * present becomes one set, in this order: Transmission Front = btdf
 * front, Transmission Back = btdf back, Reflection Front = brdf front,
 * Reflection Back = brdf back (WINDOW's front is the exterior, the
 * registry's front); Absorbed blocks are skipped.  A set has layout
 * TR_LAYOUT_SECTORS, one incidence per column (incident patch, at its
 * centre) and one sector per row (outgoing patch, with its bounds), value
 * M[o][i] in sr^-1, all in the registry convention (docs/conventions.md);
 * its format is "bsdf-xml", prov.orientation says what the file said and
 * the incidences' source is NULL.  On success *sets is a malloc'ed array
 * of *n_sets (1 to 4) sets: release each with tr_gonio_set_release, then
 * free the array.  On error *sets is NULL and *n_sets 0.  Returns 0 or a
 * negative TR_E* code with err filled in. */
int	tr_ingest_bsdf_xml(const char *name, const unsigned char *data,
	    size_t len, const char *wavelength, struct tr_gonio_set **sets,
	    size_t *n_sets, struct tr_err *err);
/* As tr_ingest_bsdf_xml, and the whole file as it came in into *doc
 * (when not NULL): every band and direction block of every Layer
 * (Absorbed ones too), with its LayerNumber and Wavelength type, the
 * root's and Material's elements (of a second Layer as "Layer2/Material/
 * ..."), the comments (model.h, struct
 * tr_bsdf_doc; release with tr_bsdf_doc_release).  Any band name is
 * read; IncidentDataStructure Columns, Rows (kept as rows = outgoing),
 * TensorTree3 and TensorTree4 (the sets are then the tree's means over
 * the patches of Klems Full, ingest/bsdftree.c).  doc->source is left
 * NULL for the caller. */
int	tr_ingest_bsdf_xml_doc(const char *name, const unsigned char *data,
	    size_t len, const char *wavelength, struct tr_gonio_set **sets,
	    size_t *n_sets, struct tr_bsdf_doc *doc, struct tr_err *err);

/* Parse a sphere-curve CSV: '#' comments, a header line "theta_deg,value"
 * or "theta_deg,value,uncertainty", one row per angle, theta strictly
 * increasing within 0..90, values within 0..1.  When the file has no
 * uncertainty column, default_rel_unc (>= 0) times the value is used; if
 * default_rel_unc < 0 a missing column is an error.  out must be
 * initialised (zeroed or released); on success it owns its arrays
 * (tr_sphere_curve_release); its prov, format and source are left alone,
 * and on error it is unchanged. */
int	tr_ingest_sphere_csv(const char *name, const unsigned char *data,
	    size_t len, double default_rel_unc, struct tr_sphere_curve *out,
	    struct tr_err *err);

/* Read and check a submission manifest at path and every file it names,
 * relative to the manifest's directory.  *out is freed with
 * tr_submission_free.  Nothing is written anywhere. */
int	tr_ingest_manifest(const char *path, struct tr_submission **out,
	    struct tr_err *err);

/* As tr_ingest_manifest, for a manifest already in memory; base_dir is
 * where its relative paths start and name is used in messages. */
int	tr_ingest_manifest_mem(const char *name, const char *base_dir,
	    const unsigned char *data, size_t len,
	    struct tr_submission **out, struct tr_err *err);

/* Camera-based goniophotometry (docs/formats.md, "Luminance images"): a
 * calibrated luminance image of one outgoing hemisphere through a fisheye
 * lens, turned into sector-averaged BSDF values. */
enum tr_fisheye {
	TR_FISHEYE_EQUIDISTANT = 0,	/* r = theta / 90 degrees */
	TR_FISHEYE_EQUISOLID = 1	/* r = sqrt 2 sin(theta / 2) */
};

struct tr_lumimg_geom {
	enum tr_fisheye	 projection;
	double		 centre_x_px;	/* from the left edge of the image */
	double		 centre_y_px;	/* from the top edge */
	double		 radius_px;	/* r = 1: theta_out 90 degrees */
	double		 phi0_deg;	/* image angle of phi_out 0,
					 * counter-clockwise from +x */
	int		 mirror;	/* phi_out runs clockwise in the
					 * image */
};

/* The sector grid to average into: rings of altitude_step_deg from the
 * normal (the first a polar cap), each other ring cut into sectors of
 * azimuth_step_deg from phi 0.  Both steps divide 90 and 360. */
struct tr_lumimg_grid {
	double	altitude_step_deg;
	double	azimuth_step_deg;
};

#define TR_LUMIMG_MIN_RADIUS_PX	16
#define TR_LUMIMG_MAX_VALUE	1e7	/* sr^-1, as sector grids */

/* Check g against an image of w x h pixels and grid on its own (ranges,
 * the disk inside the image, the steps dividing 90 and 360).  name is
 * used in messages.  Returns 0 or TR_ERANGE. */
int	tr_ingest_lumimg_check(const char *name, size_t w, size_t h,
	    const struct tr_lumimg_geom *g, const struct tr_lumimg_grid *grid,
	    struct tr_err *err);

/* Average the w x h luminance pixels lum (cd m^-2, row 0 at the top; each
 * multiplied by scale) into grid: BSDF = L / illuminance_lux per pixel,
 * weighted by the pixel's solid angle (pixels crossing a sector edge or
 * the rim are split 4 x 4), pixels where mask (may be NULL; same size)
 * is 0 left out.  A used pixel that is NaN, infinite or negative, a BSDF
 * above TR_LUMIMG_MAX_VALUE, or a sector without any used pixel is an
 * error naming name and the pixel or sector.  On success out (zeroed on
 * entry) holds one sector per grid cell in the layout of a sector-grid
 * incidence (theta/phi_in are left 0; tr_incidence_release), and
 * *t_hemi (may be NULL) the directional-hemispherical integral of the
 * pixels, sum BSDF cos(theta) dOmega.  Returns 0, TR_ERANGE or
 * TR_ENOMEM. */
int	tr_ingest_lumimg_average(const char *name, const float *lum,
	    const float *mask, size_t w, size_t h,
	    const struct tr_lumimg_geom *g, const struct tr_lumimg_grid *grid,
	    double illuminance_lux, double scale, struct tr_incidence *out,
	    double *t_hemi, struct tr_err *err);

/* One luminance image of a measurement, as the manifest gives it. */
struct tr_lumimg {
	const char		*name;		/* image, for messages */
	const unsigned char	*data;
	size_t			 len;
	const char		*mask_name;	/* NULL: no mask */
	const unsigned char	*mask;
	size_t			 mask_len;
	struct tr_lumimg_geom	 geom;
	double			 illuminance_lux;
	double			 luminance_scale;	/* to cd m^-2 */
	double			 theta_in_deg, phi_in_deg;
};

/* Decode im's image (common/image.h; floating point pixels required) and
 * its mask (any pixel type; 0 excludes), check them and average into
 * grid with tr_ingest_lumimg_average; out gets the incidence of im.
 * Returns as tr_ingest_lumimg_average, or TR_EPARSE/TR_ETOOBIG for an
 * unreadable or oversized image. */
int	tr_ingest_lumimg(const struct tr_lumimg *im,
	    const struct tr_lumimg_grid *grid, struct tr_incidence *out,
	    double *t_hemi, struct tr_err *err);

/* What a data file looks like (transreg manifest init; a data file given
 * where a manifest was expected).  kind and format are the manifest's
 * words ("btdf", "pab-opto"); ambiguous when the file cannot tell (a
 * sphere curve: transmittance or reflectance; a sector grid: BTDF or
 * BRDF), the guess being transmission; what describes it for people. */
struct tr_ingest_guess {
	const char	*kind;
	const char	*format;
	const char	*what;
	int		 ambiguous;
};

/* Guess from the content of len bytes at data, called name: a BSDF XML
 * file, a PAB-Opto file (the reader decides transmission or reflection),
 * a sphere-curve CSV or a sector grid.  Returns 0, or -1 when it is none
 * of them (g->format NULL). */
int	tr_ingest_detect(const char *name, const unsigned char *data,
	    size_t len, struct tr_ingest_guess *g);

#endif
