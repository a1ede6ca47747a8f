/*
 * tdv_ini.h -- strict, schema-driven INI loading (inih underneath).
 *
 * A schema lists the sections and keys a file may hold, each key's type,
 * range and place in a caller-owned plain struct.  Loading fills the struct
 * over its defaults (set by the caller first) and rejects, with
 * "<file>:<line>: ..." naming the key: unknown sections or keys, repeated
 * keys, text that is not a number of the key's type, non-finite numbers
 * (unless the key allows inf), values out of range, choices not listed.
 * A missing required key is reported with the file name.  Nothing is
 * clamped.  A section is "present" when its header or any of its keys
 * appears; its presence flag (an int in the struct) is then set to 1: a
 * component whose section is absent is not modelled (DESIGN §5).  A
 * required key is required when its section is present (always, for a
 * section without a flag).
 * Syntax: "[section]" and "key = value" lines, comments from ';' or '#' at
 * the start of a line or from " ;" inside one, lines of at most 197
 * characters.  Refused: "key: value", an indented line after a key (inih
 * would merge it into that value), text after "]", a section given twice.
 * Numbers are decimal in the C locale ("0.5", "-1e-3"; no hex, no "1,5");
 * inf is written "inf", "+inf" or "-inf"; a decimal too large for a double
 * ("1e999") is an error, one too small gives 0 or a subnormal.
 * Used by the scene of tdv run, the mean-field scene and kite files.
 */
#ifndef TDV_INI_H
#define TDV_INI_H

#include <stddef.h>
#include <stdio.h>

#include "tdv_status.h"

typedef enum tdv_ini_type {
  TDV_INI_DOUBLE = 0, /* double */
  TDV_INI_INT = 1,    /* int (decimal, no fraction) */
  TDV_INI_CHOICE = 2, /* int: index into choices[] */
  TDV_INI_POINT = 3,  /* double[2]: two numbers separated by blanks */
  TDV_INI_STRING = 4  /* char[max]: the trimmed text, NUL-terminated; max is
                         the capacity in bytes (2..4096), min is unused */
} tdv_ini_type;

#define TDV_INI_REQUIRED 1u  /* the key must be given */
#define TDV_INI_ALLOW_INF 2u /* "inf" (and +inf) is a legal value */

typedef struct tdv_ini_key {
  const char *section;
  const char *name;
  tdv_ini_type type;
  size_t offset;              /* offsetof(struct, field) */
  double min, max;            /* inclusive range of numbers (each component) */
  const char *const *choices; /* TDV_INI_CHOICE: NULL-terminated names */
  unsigned flags;             /* TDV_INI_REQUIRED | TDV_INI_ALLOW_INF */
  const char *doc;            /* meaning and unit, one line */
} tdv_ini_key;

#define TDV_INI_ALWAYS ((size_t)-1) /* section without a presence flag */

typedef struct tdv_ini_section {
  const char *name;
  size_t present_offset; /* offsetof an int flag, or TDV_INI_ALWAYS */
  const char *doc;
} tdv_ini_section;

typedef struct tdv_ini_schema {
  const tdv_ini_section *sections;
  size_t nsections;
  const tdv_ini_key *keys;
  size_t nkeys;
} tdv_ini_schema;

/** Load the INI text from path into target (defaults already set).
 *  lines (may be NULL) is an int array [schema->nkeys] that receives, per
 *  key, the line it was given on (0: not given), so callers can name
 *  file:line when a value is legal alone but wrong in context (e.g. a
 *  mis-oriented kite).  TDV_EIO when the file cannot be read, TDV_EPARSE for
 *  every content error (message "<path>:<line>: [section] key: what is
 *  wrong"; the first bad line in the file is reported; a file over 1 MiB
 *  or holding a NUL byte is refused), TDV_EINVAL for a NULL argument or a
 *  malformed schema (bad names, unknown section, min > max, no choices),
 *  TDV_ENOMEM, TDV_EINTERNAL if inih and tdv's line scan disagree (a bug).
 *  On failure target may be partly written.  O(lines x (keys + sections)). */
tdv_status tdv_ini_load_file(const char *path, const tdv_ini_schema *schema,
                             void *target, int *lines, tdv_err *err);

/** Same, from a NUL-terminated string; name labels messages (NULL:
 *  "(string)").  No TDV_EIO. */
tdv_status tdv_ini_load_string(const char *text, const char *name,
                               const tdv_ini_schema *schema, void *target,
                               int *lines, tdv_err *err);

/** Apply one command-line override "section.key=value" with the same
 *  checks (messages name "--set section.key"; blanks around the parts are
 *  ignored; the first '.' ends the section).  Marks the section present.
 *  A text value holding a control character (a line break) or a ';' is
 *  refused: scene.ini could not give it back (a ';' starts a comment).
 *  TDV_EPARSE for a bad assignment or value, TDV_EINVAL as for loading,
 *  TDV_ENOMEM.  On failure target is unchanged. */
tdv_status tdv_ini_set(const char *assignment, const tdv_ini_schema *schema,
                       void *target, tdv_err *err);

/** The one rule for a number in tdv's text files (scenes, kites, mesh
 *  files, a run's series.csv): the token s[0..n), followed in s by a NUL
 *  or a blank, spelled [+-] (digits [. digits] | . digits) [(e|E) [+-]
 *  digits] in the C locale, read as its nearest double (underflow gives 0
 *  or a subnormal, so every %.17g text reads back).  Hex floats, "inf",
 *  "nan", "1_000", "1,5" are not numbers here.  TDV_OK with *out;
 *  TDV_EPARSE when the token is not such a number; TDV_ERANGE when it
 *  overflows a double ("1e999").  *out untouched on failure. */
tdv_status tdv_ini_decimal(const char *s, size_t n, double *out);

/** Write the resolved values as an INI text that loads back to the same
 *  struct: present sections (and those without a flag) in schema order,
 *  every key of each in schema order (defaults included), doubles as %.17g
 *  (inf as "inf"), choices by name, points as "x y", each line followed by
 *  "  ; doc" cut to the line limit.  Each value is parsed back before it is
 *  written: TDV_ERANGE for a non-finite value the key does not allow,
 *  TDV_EINVAL for a value out of range, a choice index outside the list, a
 *  key line over 197 characters or a malformed schema; TDV_EIO on a write
 *  error.  After a failure out holds the lines written before it. */
tdv_status tdv_ini_write(FILE *out, const tdv_ini_schema *schema,
                         const void *target, tdv_err *err);

#endif /* TDV_INI_H */
