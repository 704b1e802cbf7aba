/* cmd_help.c - transreg help [COMMAND]: print a manual page as plain text.
 * The man/ pages are compiled in (tools/man2c.sh) and rendered here by a
 * renderer for the small subset of man(7) they use: .TH .SH .SS .PP .LP
 * .P .TP .IP .RS .RE .nf .fi .br .sp, the font macros (.B .I .BR .BI .IB
 * .IR .RB .RI), \f font escapes and a few character escapes; other
 * requests (.nh .ad ...) are ignored.  The words are those 'man -l' prints
 * for the same page (tests/cli/t_man.sh compares them); the line breaks
 * may differ. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"

struct man_page {
	const char		*name;
	const char *const	*lines;
};

#include "man_pages.h"

#define WIDTH		78		/* as man(1) on 80 columns */
#define BODY_INDENT	7
#define TAG_INDENT	7
#define MAX_LINE	1024
#define MAX_ARGS	16
#define NBSP		'\001'		/* "\ ": a space that does not break */

struct render {
	FILE	*fp;
	char	 line[MAX_LINE];	/* the output line being filled */
	size_t	 len;
	int	 line_indent;		/* the indent of line */
	int	 base;			/* left margin of body text */
	int	 indent;		/* margin of the next line */
	int	 nofill;
	int	 want_tag;		/* the next text is a .TP tag */
	int	 body_indent;		/* after a tag: base + this */
	int	 blank;			/* the last line written was blank */
	int	 started;		/* anything written yet */
	char	 title[128];		/* from .TH */
	char	 source[128];
	char	 date[64];
	char	 manual[128];
};

static void
put_line(struct render *r, int indent, const char *s, size_t n)
{
	size_t i;

	if (n == 0) {
		if (!r->blank && r->started)
			fputc('\n', r->fp);
		r->blank = 1;
		return;
	}
	fprintf(r->fp, "%*s", indent, "");
	for (i = 0; i < n; i++)
		fputc(s[i] == NBSP ? ' ' : s[i], r->fp);
	fputc('\n', r->fp);
	r->blank = 0;
	r->started = 1;
}

static void
flush(struct render *r)
{
	if (r->len > 0)
		put_line(r, r->line_indent, r->line, r->len);
	r->len = 0;
}

static void
blank_line(struct render *r)
{
	flush(r);
	put_line(r, 0, "", 0);
}

/* Add one word to the filled line, breaking it before WIDTH. */
static void
add_word(struct render *r, const char *w, size_t n)
{
	if (r->len > 0 && r->line_indent + r->len + 1 + n > WIDTH)
		flush(r);
	if (r->len == 0)
		r->line_indent = r->indent;
	else if (r->len < sizeof(r->line) - 1)
		r->line[r->len++] = ' ';
	if (n > sizeof(r->line) - 1 - r->len)
		n = sizeof(r->line) - 1 - r->len;
	memcpy(r->line + r->len, w, n);
	r->len += n;
}

/* Replace the escapes of s by the characters they stand for; the fonts
 * are dropped.  out holds len bytes. */
static void
unescape(const char *s, char *out, size_t len)
{
	static const struct { const char *name, *text; } chars[] = {
		{ "em", "--" }, { "en", "-" }, { "aq", "'" }, { "lq", "\"" },
		{ "rq", "\"" }, { "dq", "\"" }, { "oq", "`" }, { "cq", "'" },
		{ "co", "(C)" }, { "mi", "-" }, { "hy", "-" },
		{ NULL, NULL }
	};
	size_t n = 0, k;
	const char *add;
	char one[2] = { 0, 0 };

	for (; *s != '\0' && n + 4 < len; s++) {
		if (*s != '\\') {
			out[n++] = *s;
			continue;
		}
		add = "";
		switch (*++s) {
		case '\0':
			s--;
			break;
		case '"':
			goto done;		/* a comment to the end */
		case 'f':
			if (s[1] == '(' && s[2] != '\0' && s[3] != '\0')
				s += 3;
			else if (s[1] == '[') {
				while (s[1] != '\0' && s[1] != ']')
					s++;
				if (s[1] == ']')
					s++;
			} else if (s[1] != '\0')
				s++;
			break;
		case '(':
			if (s[1] == '\0' || s[2] == '\0')
				break;
			for (k = 0; chars[k].name != NULL; k++)
				if (strncmp(chars[k].name, s + 1, 2) == 0)
					add = chars[k].text;
			s += 2;
			break;
		case 'e': case '\\': add = "\\"; break;
		case '-': add = "-"; break;
		case '.': add = "."; break;
		case ' ': case '~': one[0] = NBSP; add = one; break;
		case '&': case '|': case '^': case 'c': case ')': break;
		default:
			one[0] = *s;
			add = one;
			break;
		}
		for (; *add != '\0' && n + 4 < len; add++)
			out[n++] = *add;
	}
done:
	out[n] = '\0';
}

/* Text for the page: a tag after .TP, a line as is without filling, or
 * words to fill. */
static void
text(struct render *r, const char *s)
{
	char buf[MAX_LINE];
	const char *p, *q;

	unescape(s, buf, sizeof(buf));
	if (r->want_tag) {
		size_t n = strlen(buf);

		r->want_tag = 0;
		flush(r);
		r->indent = r->base;
		if ((int)n + 1 <= r->body_indent) {
			/* A short tag: the body starts on its line. */
			r->line_indent = r->base;
			memcpy(r->line, buf, n);
			memset(r->line + n, NBSP, (size_t)r->body_indent - n);
			r->len = (size_t)r->body_indent - 1;
			r->indent = r->base + r->body_indent;
			return;
		}
		put_line(r, r->base, buf, n);
		r->indent = r->base + r->body_indent;
		return;
	}
	if (r->nofill) {
		flush(r);
		put_line(r, r->indent, buf, strlen(buf));
		return;
	}
	for (p = buf; *p != '\0'; p = q) {
		while (*p == ' ' || *p == '\t')
			p++;
		for (q = p; *q != '\0' && *q != ' ' && *q != '\t'; q++)
			;
		if (q > p)
			add_word(r, p, (size_t)(q - p));
	}
}

/* Split a request's arguments: by blanks, "double quoted" with "" for a
 * quote.  The pieces are written into buf.  Returns their number. */
static int
split_args(const char *s, char *buf, size_t len, char **argv)
{
	size_t n = 0;
	int argc = 0;

	while (*s != '\0' && argc < MAX_ARGS && n + 1 < len) {
		while (*s == ' ' || *s == '\t')
			s++;
		if (*s == '\0' || (s[0] == '\\' && s[1] == '"'))
			break;
		argv[argc++] = buf + n;
		if (*s == '"') {
			for (s++; *s != '\0' && n + 1 < len; s++) {
				if (*s == '"' && s[1] == '"')
					s++;
				else if (*s == '"') {
					s++;
					break;
				}
				buf[n++] = *s;
			}
		} else {
			while (*s != '\0' && *s != ' ' && *s != '\t' &&
			    n + 1 < len)
				buf[n++] = *s++;
		}
		buf[n++] = '\0';
	}
	return argc;
}

/* .B and .I: the arguments as one text, joined by blanks; .BR and the
 * other alternations: the arguments joined without blanks. */
static void
font_macro(struct render *r, int argc, char **argv, int alternate)
{
	char buf[MAX_LINE];
	size_t n = 0, k;
	int i;

	buf[0] = '\0';
	for (i = 0; i < argc; i++) {
		k = strlen(argv[i]);
		if (n + k + 2 >= sizeof(buf))
			break;
		if (i > 0 && !alternate)
			buf[n++] = ' ';
		memcpy(buf + n, argv[i], k);
		n += k;
		buf[n] = '\0';
	}
	if (n > 0)
		text(r, buf);
}

static void
header(struct render *r, int argc, char **argv)
{
	char side[160];
	int n, gap;

	snprintf(r->title, sizeof(r->title), "%s", argc > 0 ? argv[0] : "");
	snprintf(r->date, sizeof(r->date), "%s", argc > 2 ? argv[2] : "");
	snprintf(r->source, sizeof(r->source), "%s", argc > 3 ? argv[3] : "");
	snprintf(r->manual, sizeof(r->manual), "%s", argc > 4 ? argv[4] :
	    "General Commands Manual");
	snprintf(side, sizeof(side), "%s(%s)", r->title, argc > 1 ? argv[1] :
	    "");
	n = (int)strlen(side);
	gap = (WIDTH - 2 * n - (int)strlen(r->manual)) / 2;
	if (gap < 1)
		gap = 1;
	fprintf(r->fp, "%s%*s%s%*s%s\n\n", side, gap, "", r->manual,
	    WIDTH - 2 * n - (int)strlen(r->manual) - gap > 0 ?
	    WIDTH - 2 * n - (int)strlen(r->manual) - gap : 1, "", side);
	r->started = 1;
	r->blank = 1;
}

static void
footer(struct render *r)
{
	char side[160];
	int n, rest;

	blank_line(r);
	snprintf(side, sizeof(side), "%s(1)", r->title);
	n = (int)strlen(r->source);
	rest = WIDTH - n - (int)strlen(side) - (int)strlen(r->date);
	fprintf(r->fp, "%s%*s%s%*s%s\n", r->source, rest > 1 ? rest / 2 : 1, "",
	    r->date, rest > 1 ? rest - rest / 2 : 1, "", side);
}

static void
request(struct render *r, const char *line)
{
	char name[8], buf[MAX_LINE], *argv[MAX_ARGS];
	size_t n;
	int argc;

	line++;
	while (*line == ' ' || *line == '\t')
		line++;
	for (n = 0; line[n] != '\0' && line[n] != ' ' && line[n] != '\t' &&
	    n < sizeof(name) - 1; n++)
		name[n] = line[n];
	name[n] = '\0';
	argc = split_args(line + n, buf, sizeof(buf), argv);
	if (strcmp(name, "TH") == 0)
		header(r, argc, argv);
	else if (strcmp(name, "SH") == 0 || strcmp(name, "SS") == 0) {
		flush(r);
		put_line(r, 0, "", 0);
		r->want_tag = 0;
		r->base = BODY_INDENT;
		r->indent = name[1] == 'S' && name[0] == 'S' ? 3 : 0;
		font_macro(r, argc, argv, 0);
		flush(r);
		r->blank = 1;		/* none before its first text */
		r->indent = r->base;
	} else if (strcmp(name, "PP") == 0 || strcmp(name, "LP") == 0 ||
	    strcmp(name, "P") == 0) {
		blank_line(r);
		r->want_tag = 0;
		r->indent = r->base;
	} else if (strcmp(name, "TP") == 0) {
		blank_line(r);
		r->want_tag = 1;
		r->body_indent = TAG_INDENT;
	} else if (strcmp(name, "IP") == 0) {
		blank_line(r);
		r->body_indent = TAG_INDENT;
		if (argc > 0) {
			r->want_tag = 1;
			text(r, argv[0]);
		} else
			r->indent = r->base + TAG_INDENT;
	} else if (strcmp(name, "RS") == 0) {
		flush(r);
		r->base += TAG_INDENT;
		r->indent = r->base;
	} else if (strcmp(name, "RE") == 0) {
		flush(r);
		if (r->base > BODY_INDENT)
			r->base -= TAG_INDENT;
		r->indent = r->base;
	} else if (strcmp(name, "nf") == 0 || strcmp(name, "fi") == 0) {
		flush(r);
		r->nofill = name[0] == 'n';
	} else if (strcmp(name, "br") == 0)
		flush(r);
	else if (strcmp(name, "sp") == 0)
		blank_line(r);
	else if (strcmp(name, "B") == 0 || strcmp(name, "I") == 0)
		font_macro(r, argc, argv, 0);
	else if (strlen(name) == 2 && strchr("BIR", name[0]) != NULL &&
	    strchr("BIR", name[1]) != NULL && name[0] != name[1])
		font_macro(r, argc, argv, 1);
	/* Anything else (.nh, .ad, .hy, comments) changes no words. */
}

/* Write page as plain text to fp. */
static void
render(const char *const *lines, FILE *fp)
{
	struct render r;
	size_t i;

	memset(&r, 0, sizeof(r));
	r.fp = fp;
	r.base = r.indent = BODY_INDENT;
	r.body_indent = TAG_INDENT;
	for (i = 0; lines[i] != NULL; i++) {
		if (lines[i][0] == '.' || lines[i][0] == '\'')
			request(&r, lines[i]);
		else if (lines[i][0] == '\0')
			blank_line(&r);
		else
			text(&r, lines[i]);
	}
	footer(&r);
}

static const struct man_page *
find_page(const char *name)
{
	const struct man_page *p;

	if (strncmp(name, "transreg-", 9) == 0)
		name += 9;
	for (p = man_pages; p->name != NULL; p++)
		if (strcmp(p->name, name) == 0)
			return p;
	return NULL;
}

int
cmd_help(int argc, char **argv, struct cli_ctx *ctx)
{
	const struct man_page *p;
	const char *name = argc > 1 ? argv[1] : "transreg";

	(void)ctx;
	if (argc > 2)
		return cli_usage_error("help", "one command at a time");
	if ((p = find_page(name)) == NULL)
		return cli_error(CLI_EXIT_USAGE, "no manual page for '%s'; see "
		    "'transreg --help'", name);
	render(p->lines, stdout);
	return CLI_EXIT_OK;
}
