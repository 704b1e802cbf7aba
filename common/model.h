/* model.h - the in-memory data model: what a submission holds.
 *
 * ingest/ produces these structs, db/ stores and loads them, qa/ and
 * export/ consume them.  Angles follow the registry convention
 * (docs/conventions.md): every theta is 0..90 degrees from the normal of
 * its own hemisphere, every phi is 0..360 degrees in the front frame
 * (X right and Y up as seen from the front face, counter-clockwise seen
 * from the front).  BSDF values are in sr^-1. */
#ifndef TR_COMMON_MODEL_H
#define TR_COMMON_MODEL_H

#include <stddef.h>

#include "common/err.h"

enum tr_kind { TR_KIND_BTDF = 0, TR_KIND_BRDF = 1 };
enum tr_side { TR_SIDE_FRONT = 0, TR_SIDE_BACK = 1 };
enum tr_layout { TR_LAYOUT_POINTS = 0, TR_LAYOUT_SECTORS = 1 };
enum tr_quantity {
	TR_Q_TRANSMITTANCE = 0,		/* directional-hemispherical */
	TR_Q_REFLECTANCE = 1
};

/* Caps on what one submission may hold (docs/manifest.md). */
#define TR_MAX_FILE_BYTES	(64UL << 20)	/* one input file */
#define TR_MAX_MANIFEST_BYTES	(1UL << 20)
#define TR_MAX_SAMPLES		200000		/* per incidence */
#define TR_MAX_INCIDENCES	4096		/* per measurement set */
#define TR_MAX_SETS		64		/* per submission */
#define TR_MAX_FILES		8192		/* per submission */
#define TR_MAX_SPHERE_POINTS	1000
#define TR_MAX_TEXT		4096		/* any text field */

/* Provenance of one measurement set or sphere curve.  Strings are
 * malloc'ed or NULL; numbers are < 0 when unknown. */
struct tr_provenance {
	char	*lab;
	char	*instrument;
	char	*method;		/* method or standard */
	char	*operator_name;
	char	*measured_on;		/* YYYY-MM-DD */
	char	*sample_id;
	char	*sample_size;		/* free text, e.g. "300 x 300 mm" */
	double	 illuminated_diameter_mm;
	double	 detector_solid_angle_sr;
	double	 relative_uncertainty;	/* e.g. 0.15 */
	double	 detection_limit;	/* sr^-1, noise floor, if known */
	char	*orientation;		/* what the file and lab said */
	char	*notes;
};

/* The outgoing samples of one incident direction.  For TR_LAYOUT_POINTS
 * theta/phi are the sample directions; for TR_LAYOUT_SECTORS they are the
 * sector centres and the bounds arrays give each sector's extent (phi_hi
 * may exceed 360 for a sector that wraps). */
struct tr_incidence {
	double	 theta_in_deg;
	double	 phi_in_deg;
	size_t	 n;
	double	*theta_deg;
	double	*phi_deg;
	double	*value;			/* BSDF, sr^-1 */
	double	*theta_lo_deg, *theta_hi_deg;	/* sectors only */
	double	*phi_lo_deg, *phi_hi_deg;
	char	*source;		/* raw file path it came from */
};

struct tr_gonio_set {
	enum tr_kind	 kind;
	enum tr_side	 side;
	enum tr_layout	 layout;
	char		*format;	/* "pab-opto", "sector-grid" */
	struct tr_provenance prov;
	size_t		 n_inc;
	struct tr_incidence *inc;
};

struct tr_sphere_curve {
	enum tr_quantity quantity;
	enum tr_side	 side;
	char		*format;	/* "csv" */
	struct tr_provenance prov;
	size_t		 n;
	double		*theta_deg;	/* strictly increasing, 0..90 */
	double		*value;		/* 0..1 */
	double		*uncertainty;	/* absolute */
	char		*source;
};

struct tr_rawfile {
	char		*path;		/* as given, relative to the manifest */
	unsigned char	*data;
	size_t		 size;
	char		 sha256[65];
};

struct tr_submission {
	char	*manufacturer_slug, *manufacturer_name, *manufacturer_contact;
	char	*product_slug, *product_name, *product_type, *description;
	double	 thickness_mm;		/* < 0 unknown */
	char	*note;
	char	*submitter;
	double	 diffuse_reflectance;	/* declared; < 0 when absent */
	double	 specular_reflectance;
	char	*manifest_json;		/* canonical (sorted, compact) */
	size_t	 n_sets;
	struct tr_gonio_set *sets;
	size_t	 n_curves;
	struct tr_sphere_curve *curves;
	size_t	 n_raw;
	struct tr_rawfile *raw;		/* raw[0] is the manifest itself */
	char	 content_sha256[65];
};

const char	*tr_kind_name(enum tr_kind k);
const char	*tr_side_name(enum tr_side s);
const char	*tr_layout_name(enum tr_layout l);
const char	*tr_quantity_name(enum tr_quantity q);
int		 tr_kind_parse(const char *s, enum tr_kind *out);
int		 tr_side_parse(const char *s, enum tr_side *out);
int		 tr_layout_parse(const char *s, enum tr_layout *out);
int		 tr_quantity_parse(const char *s, enum tr_quantity *out);

void	tr_provenance_init(struct tr_provenance *p);
void	tr_provenance_release(struct tr_provenance *p);

/* Allocate the arrays of inc for n samples (bounds too if sectors). */
int	tr_incidence_alloc(struct tr_incidence *inc, size_t n, int sectors,
	    struct tr_err *err);
void	tr_incidence_release(struct tr_incidence *inc);
void	tr_gonio_set_release(struct tr_gonio_set *s);
int	tr_sphere_curve_alloc(struct tr_sphere_curve *c, size_t n,
	    struct tr_err *err);
void	tr_sphere_curve_release(struct tr_sphere_curve *c);
void	tr_rawfile_release(struct tr_rawfile *f);
void	tr_submission_init(struct tr_submission *s);
void	tr_submission_release(struct tr_submission *s);
void	tr_submission_free(struct tr_submission *s);

/* Compute s->content_sha256 over the canonical manifest and every raw
 * file's path, size and hash (docs/manifest.md, "content hash"). */
void	tr_submission_hash(struct tr_submission *s);

/* Whether s is a slug: 1..64 of a-z, 0-9 and '-', not starting with '-'
 * (manufacturers, products).  Slugs are the only registry text written
 * unquoted into exports (file names, Radiance identifiers). */
int	tr_slug_valid(const char *s);

/* strdup that returns NULL for NULL and caps at TR_MAX_TEXT. */
char	*tr_strdup(const char *s);

#endif
