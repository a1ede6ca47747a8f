/*
 * ini.c -- strict, schema-driven INI loading on top of inih.
 *
 * inih splits a line into section, key and value (trimmed, inline "; ..."
 * comment removed).  It also accepts more than tdv does: "key: value",
 * indented continuation lines merged into the previous value, text after a
 * section header's ']', and lines longer than its buffer (split silently in
 * two).  Its handler sees no line numbers and no empty sections.  So a line
 * scan (scan_text) runs first: it rejects what inih would accept silently,
 * marks present every section whose header appears, and lists the line of
 * every key = value pair.  inih then parses only the text before the first
 * line the scan rejected; its n-th handler call is the scan's n-th pair, so
 * every message names the first bad line of the file.
 * Values: see parse_value.  Nothing is clamped; nothing is printed.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "internal.h"
#include "tdv/tdv_ini.h"

/* inih's line buffer is INI_MAX_LINE = 200 bytes and must hold the line, its
 * "\r\n" and the NUL; a longer line would be read as two lines. */
#define MAX_LINE_CHARS 197
/* inih copies a section name into a 50-byte buffer, cutting longer names. */
#define MAX_SECTION_CHARS 49
/* Scene and kite files are a few kB; the cap stops a wrong path (a mesh
 * snapshot, a binary) from being read whole. */
#define MAX_FILE_BYTES ((size_t)1 << 20)
/* Room for one "[section] key: what is wrong" message. */
#define WHY_CHARS 200
/* Capacity limit of a text value: far above any path, small enough that a
   schema typo (a size_t offset as capacity) is caught. */
#define MAX_STRING_BYTES 4096

/* ---- small text helpers (C locale: no isspace, no locale tables) ---- */

static int is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' ||
         c == '\f';
}

static char *skip_blanks(char *s) {
  while (*s && is_blank(*s)) s++;
  return s;
}

static void strip_trailing(char *s) {
  size_t n = strlen(s);
  while (n > 0 && is_blank(s[n - 1])) s[--n] = '\0';
}

/* inih's find_chars_or_comment: first char of s in chars, or a ';' that
 * follows a blank (an inline comment), or the terminating NUL. */
static char *find_sep_or_comment(char *s, const char *chars) {
  int was_blank = 0;
  while (*s && !strchr(chars, *s) && !(was_blank && *s == ';')) {
    was_blank = is_blank(*s);
    s++;
  }
  return s;
}

static int name_char(char c, int allow_dot) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         (allow_dot && c == '.');
}

/* ---- schema lookups and checks ---- */

static int find_section(const tdv_ini_schema *sc, const char *s, size_t n) {
  for (size_t i = 0; i < sc->nsections; i++)
    if (strlen(sc->sections[i].name) == n && memcmp(sc->sections[i].name, s, n) == 0)
      return (int)i;
  return -1;
}

static int find_key(const tdv_ini_schema *sc, const char *s, size_t ns,
                    const char *k, size_t nk) {
  for (size_t i = 0; i < sc->nkeys; i++) {
    const tdv_ini_key *key = &sc->keys[i];
    if (strlen(key->section) == ns && memcmp(key->section, s, ns) == 0 &&
        strlen(key->name) == nk && memcmp(key->name, k, nk) == 0)
      return (int)i;
  }
  return -1;
}

static int valid_name(const char *s, int allow_dot) {
  if (!s || !*s) return 0;
  for (; *s; s++)
    if (!name_char(*s, allow_dot)) return 0;
  return 1;
}

static int valid_choices(const char *const *ch) {
  if (!ch || !ch[0]) return 0;
  for (; *ch; ch++)
    if (!valid_name(*ch, 1)) return 0;
  return 1;
}

/* A schema error is the caller's bug: names that could not be written back
 * (blanks, '=', ';', '.' in a section), unknown sections, repeats. O(n^2). */
static tdv_status check_schema(const tdv_ini_schema *sc, tdv_err *err) {
  if ((sc->nsections && !sc->sections) || (sc->nkeys && !sc->keys))
    return TDV_FAIL(err, TDV_EINVAL, "ini: schema: NULL section or key table");
  for (size_t i = 0; i < sc->nsections; i++) {
    const char *s = sc->sections[i].name;
    if (!valid_name(s, 0) || strlen(s) > MAX_SECTION_CHARS ||
        find_section(sc, s, strlen(s)) != (int)i)
      return TDV_FAIL(err, TDV_EINVAL, "ini: schema: bad or repeated section name '%s'",
                      s ? s : "(null)");
  }
  for (size_t i = 0; i < sc->nkeys; i++) {
    const tdv_ini_key *k = &sc->keys[i];
    int ok = k->section && valid_name(k->name, 1) &&
             find_section(sc, k->section, strlen(k->section)) >= 0 &&
             find_key(sc, k->section, strlen(k->section), k->name,
                      strlen(k->name)) == (int)i &&
             k->type >= TDV_INI_DOUBLE && k->type <= TDV_INI_STRING &&
             (k->type != TDV_INI_CHOICE || valid_choices(k->choices)) &&
             (k->type != TDV_INI_STRING || (k->max >= 2 && k->max <= MAX_STRING_BYTES)) &&
             k->min <= k->max; /* false for NaN bounds too */
    if (!ok)
      return TDV_FAIL(err, TDV_EINVAL, "ini: schema: key %zu ('%s') is malformed", i,
                      k->name ? k->name : "(null)");
  }
  return TDV_OK;
}

static void mark_present(const tdv_ini_schema *sc, int si, void *target) {
  size_t off = sc->sections[si].present_offset;
  if (off != TDV_INI_ALWAYS) {
    int one = 1;
    memcpy((char *)target + off, &one, sizeof one);
  }
}

static int is_present(const tdv_ini_schema *sc, size_t si, const void *target) {
  size_t off = sc->sections[si].present_offset;
  int flag;
  if (off == TDV_INI_ALWAYS) return 1;
  memcpy(&flag, (const char *)target + off, sizeof flag);
  return flag != 0;
}

/* ---- values ---- */

/* Length of the longest prefix of s of the form
 *   [+-] (digits [. digits*] | . digits) [(e|E) [+-] digits]
 * (0 if none).  Hex floats, "1_000", "1,5" and "infinity" do not match. */
static size_t decimal_len(const char *s) {
  size_t i = 0, mant = 0;
  if (s[i] == '+' || s[i] == '-') i++;
  while (s[i] >= '0' && s[i] <= '9') i++, mant++;
  if (s[i] == '.') {
    i++;
    while (s[i] >= '0' && s[i] <= '9') i++, mant++;
  }
  if (mant == 0) return 0;
  if (s[i] == 'e' || s[i] == 'E') {
    size_t j = i + 1, exp = 0;
    if (s[j] == '+' || s[j] == '-') j++;
    while (s[j] >= '0' && s[j] <= '9') j++, exp++;
    if (exp > 0) i = j;
  }
  return i;
}

/* Does the token s[0..n) spell word after at most one sign?  fold: ignore
 * case; prefix: the token may go on after word ("nan(0x1)"). */
static int token_is(const char *s, size_t n, const char *word, int fold, int prefix) {
  size_t w = strlen(word);
  if (n > 0 && (s[0] == '+' || s[0] == '-')) s++, n--;
  if (n < w || (!prefix && n != w)) return 0;
  for (size_t i = 0; i < w; i++) {
    char c = s[i];
    if (fold && c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
    if (c != word[i]) return 0;
  }
  return 1;
}

tdv_status tdv_ini_decimal(const char *s, size_t n, double *out) {
  double v;
  char *end;
  if (!s || !out || n == 0 || decimal_len(s) != n) return TDV_EPARSE;
  errno = 0;
  v = strtod(s, &end);
  if (end != s + n) return TDV_EPARSE; /* a caller's setlocale() changed the decimal point */
  if (errno == ERANGE && isinf(v)) return TDV_ERANGE;
  *out = v;
  return TDV_OK;
}

/* One number, the token s[0..n) (s continues with a blank or NUL):
 * tdv_ini_decimal's rule, and "inf", "+inf", "-inf" when the key allows
 * inf; nan never. */
static int parse_number(const tdv_ini_key *k, const char *s, size_t n, double *out,
                        char *why) {
  int len = n > 40 ? 40 : (int)n; /* quoted text in messages */
  double v = 0.0;
  if (token_is(s, n, "nan", 1, 1)) {
    snprintf(why, WHY_CHARS, "'%.*s': nan is not accepted", len, s);
    return 0;
  }
  if (token_is(s, n, "inf", 0, 0)) {
    if (!(k->flags & TDV_INI_ALLOW_INF)) {
      snprintf(why, WHY_CHARS, "'%.*s': this key takes finite numbers only", len, s);
      return 0;
    }
    v = s[0] == '-' ? -INFINITY : INFINITY;
  } else {
    const tdv_status st = tdv_ini_decimal(s, n, &v);
    if (st != TDV_OK) {
      snprintf(why, WHY_CHARS,
               st == TDV_ERANGE ? "'%.*s' overflows a double"
                                : "'%.*s' is not a decimal number (C locale, no hex)",
               len, s);
      return 0;
    }
  }
  if (!(v >= k->min && v <= k->max)) {
    snprintf(why, WHY_CHARS, "'%.*s' is outside [%.15g, %.15g]", len, s, k->min, k->max);
    return 0;
  }
  *out = v;
  return 1;
}

static int parse_int(const tdv_ini_key *k, const char *s, int *out, char *why) {
  size_t i = (s[0] == '+' || s[0] == '-') ? 1 : 0, d = i;
  long v;
  while (s[d] >= '0' && s[d] <= '9') d++;
  if (d == i || s[d] != '\0') {
    snprintf(why, WHY_CHARS, "'%.40s' is not an integer", s);
    return 0;
  }
  errno = 0;
  v = strtol(s, NULL, 10);
  if (errno == ERANGE || v < INT_MIN || v > INT_MAX) {
    snprintf(why, WHY_CHARS, "'%.40s' is outside the int range", s);
    return 0;
  }
  if (!((double)v >= k->min && (double)v <= k->max)) {
    snprintf(why, WHY_CHARS, "'%.40s' is outside [%.15g, %.15g]", s, k->min, k->max);
    return 0;
  }
  *out = (int)v;
  return 1;
}

static int parse_choice(const tdv_ini_key *k, const char *s, int *out, char *why) {
  size_t used;
  for (int i = 0; k->choices[i]; i++)
    if (strcmp(k->choices[i], s) == 0) {
      *out = i;
      return 1;
    }
  used = (size_t)snprintf(why, WHY_CHARS, "'%.40s' is not one of:", s);
  for (int i = 0; k->choices[i] && used < WHY_CHARS; i++)
    used += (size_t)snprintf(why + used, WHY_CHARS - used, "%s %s", i ? "," : "",
                             k->choices[i]);
  return 0;
}

/* Two numbers separated by blanks ("x y"). */
static int parse_point(const tdv_ini_key *k, const char *s, double out[2], char *why) {
  const char *tok[3];
  size_t len[3];
  int n = 0;
  while (*s) {
    const char *t = s;
    while (*s && !is_blank(*s)) s++;
    if (n < 3) tok[n] = t, len[n] = (size_t)(s - t);
    n++;
    while (*s && is_blank(*s)) s++;
  }
  if (n != 2) {
    snprintf(why, WHY_CHARS, "expected two numbers separated by blanks, got %d", n);
    return 0;
  }
  return parse_number(k, tok[0], len[0], &out[0], why) &&
         parse_number(k, tok[1], len[1], &out[1], why);
}

static size_t field_size(tdv_ini_type t) {
  return t == TDV_INI_DOUBLE ? sizeof(double)
         : t == TDV_INI_POINT ? 2 * sizeof(double)
                              : sizeof(int);
}

/* Parse the trimmed value text s for key k and store it at field (written
 * only on success).  On failure why holds the reason. */
static int parse_value(const tdv_ini_key *k, const char *s, void *field, char *why) {
  union { double d[2]; int i; } v;
  int ok;
  if (*s == '\0') {
    snprintf(why, WHY_CHARS, "empty value");
    return 0;
  }
  if (k->type == TDV_INI_STRING) {
    size_t len = strlen(s);
    for (size_t i = 0; i < len; i++)
      if ((unsigned char)s[i] < 0x20 || s[i] == 0x7f || s[i] == ';') {
        snprintf(why, WHY_CHARS,
                 s[i] == ';' ? "text holds a ';', which would start a comment in scene.ini"
                             : "text holds a control character (byte %d), a line break or tab",
                 (unsigned char)s[i]);
        return 0;
      }
    if (len + 1 > (size_t)k->max) {
      snprintf(why, WHY_CHARS, "text longer than %d characters", (int)k->max - 1);
      return 0;
    }
    memcpy(field, s, len + 1);
    return 1;
  }
  switch (k->type) {
    case TDV_INI_DOUBLE: ok = parse_number(k, s, strlen(s), &v.d[0], why); break;
    case TDV_INI_INT: ok = parse_int(k, s, &v.i, why); break;
    case TDV_INI_CHOICE: ok = parse_choice(k, s, &v.i, why); break;
    default: ok = parse_point(k, s, v.d, why); break;
  }
  if (ok) memcpy(field, &v, field_size(k->type));
  return ok;
}

/* ---- the line scan ---- */

typedef struct scan_state {
  const tdv_ini_schema *schema;
  void *target;
  unsigned char *header_seen; /* [nsections] */
  int *pair_lines;            /* [number of lines]: line of each pair */
  size_t npairs;
  int section;                   /* current section, -1 before any */
  char last_key[MAX_LINE_CHARS + 1]; /* last key since the header, or "" */
} scan_state;

static int scan_header(scan_state *st, char *start, char *why) {
  char *end = find_sep_or_comment(start + 1, "]");
  char *rest;
  int si;
  if (*end != ']') {
    snprintf(why, WHY_CHARS, "section header without ']'");
    return 0;
  }
  rest = skip_blanks(end + 1);
  if (*rest && *rest != ';') {
    snprintf(why, WHY_CHARS, "text after the ']' of a section header");
    return 0;
  }
  *end = '\0';
  si = find_section(st->schema, start + 1, strlen(start + 1));
  if (si < 0) {
    snprintf(why, WHY_CHARS, "unknown section [%.60s]", start + 1);
    return 0;
  }
  if (st->header_seen[si]) {
    snprintf(why, WHY_CHARS, "section [%s] given twice", start + 1);
    return 0;
  }
  st->header_seen[si] = 1;
  st->section = si;
  st->last_key[0] = '\0';
  mark_present(st->schema, si, st->target);
  return 1;
}

/* Classify one line (NUL-terminated, at most MAX_LINE_CHARS) as inih will:
 * blank or comment, continuation, header, pair; reject what tdv does not
 * accept.  A continuation is inih's rule: an indented line after a pair of
 * the same section, blank and comment lines in between not counting. */
static int scan_line(scan_state *st, char *line, int lineno, char *why) {
  char *start = line, *sep;
  if (lineno == 1 && (unsigned char)line[0] == 0xEF &&
      (unsigned char)line[1] == 0xBB && (unsigned char)line[2] == 0xBF)
    start += 3; /* UTF-8 byte order mark, skipped by inih too */
  strip_trailing(start);
  start = skip_blanks(start);
  if (*start == '\0' || *start == ';' || *start == '#') return 1;
  if (start > line && st->last_key[0]) {
    snprintf(why, WHY_CHARS,
             "indented line would continue the value of '%.60s'; remove the indent",
             st->last_key);
    return 0;
  }
  if (*start == '[') return scan_header(st, start, why);
  sep = find_sep_or_comment(start, "=:");
  if (*sep != '=') {
    snprintf(why, WHY_CHARS, *sep == ':' ? "':' is not a separator: write 'key = value'"
                                         : "expected 'key = value' or '[section]'");
    return 0;
  }
  *sep = '\0';
  strip_trailing(start);
  snprintf(st->last_key, sizeof st->last_key, "%s", start);
  st->pair_lines[st->npairs++] = lineno;
  return 1;
}

/* Scan text; on a rejected line return its number and the offset of its
 * first byte (*cut), else 0. */
static int scan_text(scan_state *st, const char *text, size_t *cut, char *why) {
  char line[MAX_LINE_CHARS + 1];
  const char *p = text;
  for (int lineno = 1; *p; lineno++) {
    const char *nl = strchr(p, '\n');
    size_t n = nl ? (size_t)(nl - p) : strlen(p);
    int ok = n <= MAX_LINE_CHARS;
    if (ok) {
      memcpy(line, p, n);
      line[n] = '\0';
      ok = scan_line(st, line, lineno, why);
    } else {
      snprintf(why, WHY_CHARS, "line longer than %d characters", MAX_LINE_CHARS);
    }
    if (!ok) {
      *cut = (size_t)(p - text);
      return lineno;
    }
    p = nl ? nl + 1 : p + n;
  }
  return 0;
}

/* ---- the inih handler ---- */

typedef struct pair_state {
  const tdv_ini_schema *schema;
  void *target;
  int *lines;            /* [nkeys]: caller's, or key_line */
  const int *pair_lines; /* from the scan */
  size_t npairs, ncalls;
  int fail_line; /* 0 while no pair failed */
  char why[WHY_CHARS];
} pair_state;

static int on_pair(void *user, const char *section, const char *name,
                   const char *value) {
  pair_state *st = user;
  size_t call = st->ncalls++;
  int ki, line;
  if (st->fail_line || call >= st->npairs) return 0;
  line = st->pair_lines[call];
  ki = find_key(st->schema, section, strlen(section), name, strlen(name));
  if (ki < 0) {
    if (section[0] == '\0')
      snprintf(st->why, WHY_CHARS, "key '%.60s' before any [section]", name);
    else
      snprintf(st->why, WHY_CHARS, "unknown key '%.60s' in [%s]", name, section);
  } else if (st->lines[ki]) {
    snprintf(st->why, WHY_CHARS, "[%s] %s: given twice (first on line %d)", section,
             name, st->lines[ki]);
  } else {
    char why[WHY_CHARS];
    if (parse_value(&st->schema->keys[ki], value,
                    (char *)st->target + st->schema->keys[ki].offset, why)) {
      st->lines[ki] = line;
      return 1;
    }
    snprintf(st->why, WHY_CHARS, "[%s] %s: %.150s", section, name, why);
  }
  st->fail_line = line;
  return 0;
}

/* ---- loading ---- */

static tdv_status check_required(const tdv_ini_schema *sc, const void *target,
                                 const int *lines, const char *name, tdv_err *err) {
  for (size_t i = 0; i < sc->nkeys; i++) {
    const tdv_ini_key *k = &sc->keys[i];
    int si = find_section(sc, k->section, strlen(k->section));
    if ((k->flags & TDV_INI_REQUIRED) && !lines[i] && is_present(sc, (size_t)si, target))
      return TDV_FAIL(err, TDV_EPARSE, "%s: [%s] %s is required", name, k->section,
                      k->name);
  }
  return TDV_OK;
}

/* text: a writable copy (cut at the first rejected line). */
static tdv_status load_text(char *text, const char *name, const tdv_ini_schema *sc,
                            void *target, int *lines, tdv_err *err) {
  size_t nlines = 1, cut = 0;
  scan_state scan;
  pair_state pairs;
  char why[WHY_CHARS];
  int bad_line, rc;
  tdv_status s = TDV_ENOMEM;
  for (const char *p = text; *p; p++) nlines += *p == '\n';
  memset(&scan, 0, sizeof scan);
  memset(&pairs, 0, sizeof pairs);
  scan.schema = sc;
  scan.target = target;
  scan.section = -1;
  scan.header_seen = tdvi_calloc(sc->nsections, 1, "ini: section flags", err);
  scan.pair_lines = tdvi_calloc(nlines, sizeof(int), "ini: pair lines", err);
  pairs.lines = lines ? lines : tdvi_calloc(sc->nkeys, sizeof(int), "ini: key lines", err);
  if (!scan.header_seen || !scan.pair_lines || !pairs.lines) goto done;
  if (lines) memset(lines, 0, sc->nkeys * sizeof(int));
  bad_line = scan_text(&scan, text, &cut, why);
  if (bad_line) text[cut] = '\0';
  pairs.schema = sc;
  pairs.target = target;
  pairs.pair_lines = scan.pair_lines;
  pairs.npairs = scan.npairs;
  rc = ini_parse_string(text, on_pair, &pairs);
  if (pairs.fail_line)
    s = TDV_FAIL(err, TDV_EPARSE, "%s:%d: %s", name, pairs.fail_line, pairs.why);
  else if (rc != 0 || pairs.ncalls != pairs.npairs)
    s = TDV_FAIL(err, TDV_EINTERNAL, "ini: %s: inih and the line scan disagree (%d)",
                 name, rc);
  else if (bad_line)
    s = TDV_FAIL(err, TDV_EPARSE, "%s:%d: %s", name, bad_line, why);
  else
    s = check_required(sc, target, pairs.lines, name, err);
done:
  free(scan.header_seen);
  free(scan.pair_lines);
  if (!lines) free(pairs.lines);
  return s;
}

tdv_status tdv_ini_load_string(const char *text, const char *name,
                               const tdv_ini_schema *schema, void *target,
                               int *lines, tdv_err *err) {
  size_t n;
  char *copy;
  tdv_status s;
  if (!text || !schema || !target)
    return TDV_FAIL(err, TDV_EINVAL, "ini: NULL text, schema or target");
  if ((s = check_schema(schema, err)) != TDV_OK) return s;
  if (!name) name = "(string)";
  n = strlen(text);
  copy = tdvi_calloc(n + 1, 1, "ini: text copy", err);
  if (!copy) return TDV_ENOMEM;
  memcpy(copy, text, n);
  s = load_text(copy, name, schema, target, lines, err);
  free(copy);
  return s;
}

tdv_status tdv_ini_load_file(const char *path, const tdv_ini_schema *schema,
                             void *target, int *lines, tdv_err *err) {
  FILE *f;
  char *buf;
  size_t n;
  int read_error;
  const char *nul;
  tdv_status s;
  if (!path || !schema || !target)
    return TDV_FAIL(err, TDV_EINVAL, "ini: NULL path, schema or target");
  if ((s = check_schema(schema, err)) != TDV_OK) return s;
  buf = tdvi_calloc(MAX_FILE_BYTES + 2, 1, "ini: file buffer", err);
  if (!buf) return TDV_ENOMEM;
  f = fopen(path, "rb");
  if (!f) {
    s = TDV_FAIL(err, TDV_EIO, "%s: cannot open: %s", path, strerror(errno));
    free(buf);
    return s;
  }
  errno = 0;
  n = fread(buf, 1, MAX_FILE_BYTES + 1, f);
  read_error = ferror(f) ? (errno ? errno : EIO) : 0;
  fclose(f);
  nul = memchr(buf, '\0', n);
  if (read_error) { /* EISDIR: a folder given as the file */
    s = TDV_FAIL(err, TDV_EIO, "%s: cannot read: %s", path, strerror(read_error));
  } else if (n > MAX_FILE_BYTES) {
    s = TDV_FAIL(err, TDV_EPARSE, "%s: larger than %zu bytes", path, MAX_FILE_BYTES);
  } else if (nul) {
    int line = 1;
    for (const char *p = buf; p < nul; p++) line += *p == '\n';
    s = TDV_FAIL(err, TDV_EPARSE, "%s:%d: NUL byte in the text", path, line);
  } else {
    s = load_text(buf, path, schema, target, lines, err);
  }
  free(buf);
  return s;
}

/* ---- command-line overrides ---- */

/* Trim blanks from both ends of s[0..*n); returns the new start. */
static const char *trim_span(const char *s, size_t *n) {
  while (*n > 0 && is_blank(*s)) s++, (*n)--;
  while (*n > 0 && is_blank(s[*n - 1])) (*n)--;
  return s;
}

tdv_status tdv_ini_set(const char *assignment, const tdv_ini_schema *schema,
                       void *target, tdv_err *err) {
  const char *eq, *dot, *sec, *key, *val;
  size_t ns, nk, nv;
  char why[WHY_CHARS], *copy;
  int si, ki, ok;
  tdv_status s;
  if (!assignment || !schema || !target)
    return TDV_FAIL(err, TDV_EINVAL, "ini: NULL assignment, schema or target");
  if ((s = check_schema(schema, err)) != TDV_OK) return s;
  eq = strchr(assignment, '=');
  dot = eq ? memchr(assignment, '.', (size_t)(eq - assignment)) : NULL;
  if (!dot)
    return TDV_FAIL(err, TDV_EPARSE, "--set %.60s: expected section.key=value", assignment);
  ns = (size_t)(dot - assignment);
  nk = (size_t)(eq - dot - 1);
  nv = strlen(eq + 1);
  sec = trim_span(assignment, &ns);
  key = trim_span(dot + 1, &nk);
  val = trim_span(eq + 1, &nv);
  si = find_section(schema, sec, ns);
  ki = find_key(schema, sec, ns, key, nk);
  if (si < 0)
    return TDV_FAIL(err, TDV_EPARSE, "--set %.*s.%.*s: unknown section [%.*s]", (int)ns,
                    sec, (int)nk, key, (int)ns, sec);
  if (ki < 0)
    return TDV_FAIL(err, TDV_EPARSE, "--set %.*s.%.*s: unknown key '%.*s' in [%.*s]",
                    (int)ns, sec, (int)nk, key, (int)nk, key, (int)ns, sec);
  copy = tdvi_calloc(nv + 1, 1, "ini: --set value", err);
  if (!copy) return TDV_ENOMEM;
  memcpy(copy, val, nv);
  ok = parse_value(&schema->keys[ki], copy,
                   (char *)target + schema->keys[ki].offset, why);
  free(copy);
  if (!ok)
    return TDV_FAIL(err, TDV_EPARSE, "--set %.*s.%.*s: %s", (int)ns, sec, (int)nk, key, why);
  mark_present(schema, si, target);
  return TDV_OK;
}

/* ---- writing ---- */

/* Text of the value at field; 0 for a choice index outside its list. */
static int format_value(const tdv_ini_key *k, const void *field, char *buf, size_t n) {
  double d[2];
  int i, count = 0;
  switch (k->type) {
    case TDV_INI_DOUBLE:
      memcpy(d, field, sizeof(double));
      snprintf(buf, n, "%.17g", d[0]);
      return 1;
    case TDV_INI_POINT:
      memcpy(d, field, 2 * sizeof(double));
      snprintf(buf, n, "%.17g %.17g", d[0], d[1]);
      return 1;
    case TDV_INI_INT:
      memcpy(&i, field, sizeof i);
      snprintf(buf, n, "%d", i);
      return 1;
    case TDV_INI_STRING:
      snprintf(buf, n, "%s", (const char *)field);
      return 1;
    default:
      memcpy(&i, field, sizeof i);
      while (k->choices[count]) count++;
      if (i < 0 || i >= count) return 0;
      snprintf(buf, n, "%s", k->choices[i]);
      return 1;
  }
}

static int all_finite(const tdv_ini_key *k, const void *field) {
  double d[2] = {0.0, 0.0};
  if (k->type != TDV_INI_DOUBLE && k->type != TDV_INI_POINT) return 1;
  memcpy(d, field, field_size(k->type));
  return isfinite(d[0]) && isfinite(d[1]);
}

/* Print head, then "  ; doc" cut to the line limit (doc: first line only). */
static tdv_status put_line(FILE *out, const char *head, const char *doc, tdv_err *err) {
  int room = MAX_LINE_CHARS - (int)strlen(head) - 4;
  int ndoc = doc ? (int)strcspn(doc, "\r\n") : 0;
  int rc;
  if (ndoc > room) ndoc = room;
  rc = ndoc > 0 ? fprintf(out, "%s  ; %.*s\n", head, ndoc, doc) : fprintf(out, "%s\n", head);
  return rc < 0 ? TDV_FAIL(err, TDV_EIO, "ini: write failed: %s", strerror(errno)) : TDV_OK;
}

/* One "key = value  ; doc" line; the text is parsed back first, so a value
 * that would not load (NaN, out of range) is refused, not written. */
static tdv_status write_key(FILE *out, const tdv_ini_key *k, const void *target,
                            tdv_err *err) {
  const void *field = (const char *)target + k->offset;
  char val[MAX_LINE_CHARS + 1], line[2 * MAX_LINE_CHARS + 8], why[WHY_CHARS];
  union { double d[2]; int i; char s[MAX_LINE_CHARS + 1]; } back;
  /* An empty text is "not given": leaving the key out loads back the same. */
  if (k->type == TDV_INI_STRING && ((const char *)field)[0] == '\0') return TDV_OK;
  if (!format_value(k, field, val, sizeof val))
    return TDV_FAIL(err, TDV_EINVAL, "ini: write: [%s] %s: choice index out of range",
                    k->section, k->name);
  if (!parse_value(k, val, &back, why))
    return TDV_FAIL(err, all_finite(k, field) ? TDV_EINVAL : TDV_ERANGE,
                    "ini: write: [%s] %s: %.120s", k->section, k->name, why);
  if (strlen(k->name) + strlen(val) + 3 > MAX_LINE_CHARS)
    return TDV_FAIL(err, TDV_EINVAL, "ini: write: [%s] %s: line longer than %d characters",
                    k->section, k->name, MAX_LINE_CHARS);
  snprintf(line, sizeof line, "%s = %s", k->name, val);
  return put_line(out, line, k->doc, err);
}

tdv_status tdv_ini_write(FILE *out, const tdv_ini_schema *schema, const void *target,
                         tdv_err *err) {
  tdv_status s;
  int first = 1;
  if (!out || !schema || !target)
    return TDV_FAIL(err, TDV_EINVAL, "ini: NULL stream, schema or target");
  if ((s = check_schema(schema, err)) != TDV_OK) return s;
  for (size_t si = 0; si < schema->nsections; si++) {
    const tdv_ini_section *sec = &schema->sections[si];
    char head[MAX_SECTION_CHARS + 3];
    if (!is_present(schema, si, target)) continue;
    if (!first && fputc('\n', out) == EOF)
      return TDV_FAIL(err, TDV_EIO, "ini: write failed: %s", strerror(errno));
    first = 0;
    snprintf(head, sizeof head, "[%s]", sec->name);
    if ((s = put_line(out, head, sec->doc, err)) != TDV_OK) return s;
    for (size_t ki = 0; ki < schema->nkeys; ki++)
      if (strcmp(schema->keys[ki].section, sec->name) == 0 &&
          (s = write_key(out, &schema->keys[ki], target, err)) != TDV_OK)
        return s;
  }
  if (ferror(out)) return TDV_FAIL(err, TDV_EIO, "ini: write failed: %s", strerror(errno));
  return TDV_OK;
}
