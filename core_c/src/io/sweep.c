/*
 * sweep.c -- the sweep file (tdv_sweep.h): a run scene with a [sweep]
 * section of axes and optional [slurm] and [report] sections, and the runs
 * of its grid.  The file is split by lines into its four parts, each
 * keeping every line number (the other parts' lines blanked): the scene
 * part is read by the scene's own schema, [slurm] and [report] by small
 * schemas, and [sweep], whose keys are scene keys, here.  Every axis value is checked against
 * its key when the file is loaded, so a run's scene can only fail the
 * scene's combination checks.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "tdv/tdv_sweep.h"

/* Sweep files are scene files: a few kB (ini.c's limit is 1 MiB). */
#define SWEEP_FILE_MAX ((size_t)1 << 20)
/* Longest text of one axis value. */
#define SWEEP_VALUE_MAX 200
/* Most values on one axis and runs in one sweep: far above any grid a
   machine or a cluster runs, low enough to refuse a typo's 1e9. */
#define SWEEP_AXIS_MAX 100000
#define SWEEP_RUNS_MAX 1000000

typedef struct axis {
  char key[SWEEP_VALUE_MAX]; /* "section.key" */
  int line;
  int n;                     /* values */
  char (*values)[SWEEP_VALUE_MAX];
  int zipped;
} axis;

struct tdv_sweep {
  const char *path;
  tdv_scene base;
  tdv_sweep_slurm slurm;
  tdv_sweep_report report;
  axis axes[TDV_SWEEP_MAX_AXES];
  int naxes;
  int replicates, zip_line, late_line, replicates_line;
  double late;
  int points;
};

/* ---- text helpers ---- */

static int blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/* s[0..n) trimmed of blanks, as [*b, *e). */
static void trim(const char *s, size_t n, const char **b, const char **e) {
  *b = s;
  *e = s + n;
  while (*b < *e && blank(**b)) (*b)++;
  while (*e > *b && blank((*e)[-1])) (*e)--;
}

/* The end of the value in line[0..n): before an inline " ;" comment
   (inih's rule: a ';' after a blank). */
static size_t value_end(const char *line, size_t n) {
  for (size_t i = 1; i < n; i++)
    if (line[i] == ';' && blank(line[i - 1])) return i;
  return n;
}

static tdv_status read_text(const char *path, char **text, tdv_err *err) {
  FILE *f = fopen(path, "rb");
  size_t n;
  if (!f) return TDV_FAIL(err, TDV_EIO, "sweep %s: cannot open: %s", path, strerror(errno));
  *text = tdvi_calloc(SWEEP_FILE_MAX + 2, 1, "sweep file", err);
  if (!*text) {
    fclose(f);
    return TDV_ENOMEM;
  }
  n = fread(*text, 1, SWEEP_FILE_MAX + 1, f);
  fclose(f);
  if (n > SWEEP_FILE_MAX)
    return TDV_FAIL(err, TDV_EPARSE, "sweep %s: larger than %zu bytes", path, SWEEP_FILE_MAX);
  if (memchr(*text, '\0', n)) return TDV_FAIL(err, TDV_EPARSE, "sweep %s: NUL byte", path);
  return TDV_OK;
}

/* The section a header line names ("sweep", "slurm", other), or NULL when
   the line is not a header.  name[cap]. */
static const char *header_of(const char *line, size_t n, char *name, size_t cap) {
  const char *b, *e, *close;
  trim(line, n, &b, &e);
  if (b == e || *b != '[') return NULL;
  close = memchr(b, ']', (size_t)(e - b));
  if (!close || (size_t)(close - b - 1) >= cap) return NULL;
  trim(b + 1, (size_t)(close - b - 1), &b, &e);
  memcpy(name, b, (size_t)(e - b));
  name[e - b] = '\0';
  return name;
}

/* Split text into the scene part, the [slurm] and [report] parts (same
   lines, the others blanked) and calls of on_sweep for each line inside
   [sweep]. */
typedef tdv_status (*sweep_line_fn)(tdv_sweep *sw, const char *line, size_t n, int lineno,
                                    tdv_err *err);

static tdv_status split(tdv_sweep *sw, char *text, char *slurm, char *report,
                        sweep_line_fn on_sweep, tdv_err *err) {
  char *p = text, name[64];
  int lineno = 1;
  enum { SCENE, SWEEP, SLURM, REPORT } part = SCENE;
  for (; *p; lineno++) {
    char *nl = strchr(p, '\n');
    size_t n = nl ? (size_t)(nl - p) : strlen(p);
    const char *h = header_of(p, n, name, sizeof name);
    if (h)
      part = !strcmp(h, "sweep")    ? SWEEP
             : !strcmp(h, "slurm")  ? SLURM
             : !strcmp(h, "report") ? REPORT
                                    : SCENE;
    if (part != SCENE) {
      tdv_status st = TDV_OK;
      if (part == SLURM) memcpy(slurm + (p - text), p, n);
      else if (part == REPORT) memcpy(report + (p - text), p, n);
      else if (!h) st = on_sweep(sw, p, n, lineno, err);
      if (st != TDV_OK) return st;
      memset(p, ' ', n); /* keeps the line, blank, in the scene part */
    }
    p = nl ? nl + 1 : p + n;
  }
  return TDV_OK;
}

/* ---- [sweep] lines ---- */

static tdv_status bad(const tdv_sweep *sw, int line, const char *key, const char *why,
                      tdv_err *err) {
  return TDV_FAIL(err, TDV_EPARSE, "sweep %s:%d: [sweep] %.60s: %s", sw->path, line, key, why);
}

/* A scene key "section.key" of the run scene's schema? */
static int scene_key(const char *key) {
  const tdv_ini_schema *sc = tdv_scene_schema();
  const char *dot = strchr(key, '.');
  if (!dot) return 0;
  for (size_t i = 0; i < sc->nkeys; i++)
    if (strlen(sc->keys[i].section) == (size_t)(dot - key) &&
        !strncmp(sc->keys[i].section, key, (size_t)(dot - key)) &&
        !strcmp(sc->keys[i].name, dot + 1))
      return 1;
  return 0;
}

/* Shortest %.*g text of v that reads back to v. */
static void shortest(double v, char *buf, size_t cap) {
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(buf, cap, "%.*g", digits, v);
    if (strtod(buf, NULL) == v) return;
  }
}

/* The values of an axis from its text: "start:stop:count" or a list. */
static tdv_status axis_values(tdv_sweep *sw, axis *a, const char *b, const char *e,
                              tdv_err *err) {
  char text[SWEEP_VALUE_MAX * 4];
  const char *c1 = memchr(b, ':', (size_t)(e - b));
  size_t len = (size_t)(e - b);
  if (len >= sizeof text) return bad(sw, a->line, a->key, "value list too long", err);
  memcpy(text, b, len);
  text[len] = '\0';
  if (c1) { /* a range */
    double start, stop;
    long count;
    char tail;
    if (sscanf(text, "%lf:%lf:%ld%c", &start, &stop, &count, &tail) != 3 || count < 1 ||
        count > SWEEP_AXIS_MAX || !isfinite(start) || !isfinite(stop))
      return bad(sw, a->line, a->key, "a range is start:stop:count, count >= 1", err);
    a->n = (int)count;
    if (!(a->values = tdvi_calloc((size_t)count, sizeof *a->values, "sweep axis", err)))
      return TDV_ENOMEM;
    for (long i = 0; i < count; i++)
      shortest(count == 1 ? start : start + (stop - start) * (double)i / (double)(count - 1),
               a->values[i], SWEEP_VALUE_MAX);
    return TDV_OK;
  }
  a->n = 1;
  for (const char *q = text; *q; q++) a->n += *q == ',';
  if (a->n > SWEEP_AXIS_MAX) return bad(sw, a->line, a->key, "too many values", err);
  if (!(a->values = tdvi_calloc((size_t)a->n, sizeof *a->values, "sweep axis", err)))
    return TDV_ENOMEM;
  {
    const char *q = text;
    for (int i = 0; i < a->n; i++) {
      const char *comma = strchr(q, ','), *vb, *ve;
      size_t n = comma ? (size_t)(comma - q) : strlen(q);
      trim(q, n, &vb, &ve);
      if (vb == ve) {
        char why[64];
        snprintf(why, sizeof why, "value %d of the axis is empty", i + 1);
        return bad(sw, a->line, a->key, why, err);
      }
      memcpy(a->values[i], vb, (size_t)(ve - vb));
      q = comma ? comma + 1 : q + n;
    }
  }
  return TDV_OK;
}

/* Every value of axis a is legal for its key (tdv_ini_set on a scratch
   scene: the key's type, range and choices). */
static tdv_status check_values(tdv_sweep *sw, const axis *a, tdv_err *err) {
  for (int i = 0; i < a->n; i++) {
    tdv_scene scratch = sw->base;
    char assign[2 * SWEEP_VALUE_MAX + 2];
    tdv_err e = {0};
    snprintf(assign, sizeof assign, "%s=%s", a->key, a->values[i]);
    if (tdv_scene_set(&scratch, assign, &e) != TDV_OK) {
      const char *why = strstr(e.msg, ": ");
      char msg[256];
      snprintf(msg, sizeof msg, "value %d: %.180s", i + 1, why ? why + 2 : e.msg);
      return bad(sw, a->line, a->key, msg, err);
    }
  }
  return TDV_OK;
}

static tdv_status plain_int(tdv_sweep *sw, int line, const char *key, const char *b,
                            const char *e, long lo, long hi, int *out, tdv_err *err) {
  char text[64], *end, why[160];
  long v;
  size_t n = (size_t)(e - b);
  if (n == 0 || n >= sizeof text) return bad(sw, line, key, "needs an integer", err);
  memcpy(text, b, n);
  text[n] = '\0';
  errno = 0;
  v = strtol(text, &end, 10);
  if (*end || errno || v < lo || v > hi) {
    snprintf(why, sizeof why, "'%s' is not an integer in [%ld, %ld]", text, lo, hi);
    return bad(sw, line, key, why, err);
  }
  *out = (int)v;
  return TDV_OK;
}

/* The axis index of key, or -1. */
static int axis_index(const tdv_sweep *sw, const char *key) {
  for (int i = 0; i < sw->naxes; i++)
    if (!strcmp(sw->axes[i].key, key)) return i;
  return -1;
}

static tdv_status on_sweep_line(tdv_sweep *sw, const char *line, size_t n, int lineno,
                                tdv_err *err) {
  const char *b, *e, *eq, *kb, *ke, *vb, *ve;
  char key[SWEEP_VALUE_MAX];
  trim(line, n, &b, &e);
  if (b == e || *b == ';' || *b == '#') return TDV_OK;
  eq = memchr(b, '=', (size_t)(e - b));
  if (!eq) return TDV_FAIL(err, TDV_EPARSE, "sweep %s:%d: [sweep]: expected 'key = value'",
                           sw->path, lineno);
  trim(b, (size_t)(eq - b), &kb, &ke);
  trim(eq + 1, value_end(eq + 1, (size_t)(e - eq - 1)), &vb, &ve);
  if (kb == ke || (size_t)(ke - kb) >= sizeof key)
    return TDV_FAIL(err, TDV_EPARSE, "sweep %s:%d: [sweep]: no key", sw->path, lineno);
  memcpy(key, kb, (size_t)(ke - kb));
  key[ke - kb] = '\0';
  if (!strcmp(key, "replicates")) {
    if (sw->replicates_line) return bad(sw, lineno, key, "given twice", err);
    sw->replicates_line = lineno;
    return plain_int(sw, lineno, key, vb, ve, 1, SWEEP_RUNS_MAX, &sw->replicates, err);
  }
  if (!strcmp(key, "late")) {
    char text[64], *end;
    size_t len = (size_t)(ve - vb);
    if (sw->late_line) return bad(sw, lineno, key, "given twice", err);
    sw->late_line = lineno;
    if (len == 0 || len >= sizeof text) return bad(sw, lineno, key, "needs a number", err);
    memcpy(text, vb, len);
    text[len] = '\0';
    sw->late = strtod(text, &end);
    if (*end || !(sw->late > 0 && sw->late <= 1))
      return bad(sw, lineno, key, "needs a fraction in (0, 1]", err);
    return TDV_OK;
  }
  if (!strcmp(key, "zip")) {
    if (sw->zip_line) return bad(sw, lineno, key, "given twice", err);
    sw->zip_line = lineno;
    return TDV_OK; /* its keys are read once every axis is known */
  }
  if (!scene_key(key))
    return bad(sw, lineno, key, strchr(key, '.') ? "not a key of the run scene"
                                                 : "unknown key (axes are SECTION.KEY)", err);
  if (axis_index(sw, key) >= 0) return bad(sw, lineno, key, "axis given twice", err);
  if (sw->naxes == TDV_SWEEP_MAX_AXES) return bad(sw, lineno, key, "too many axes", err);
  {
    axis *a = &sw->axes[sw->naxes++];
    memcpy(a->key, key, strlen(key) + 1);
    a->line = lineno;
    if (vb == ve) return bad(sw, lineno, key, "empty axis: no values", err);
    return axis_values(sw, a, vb, ve, err);
  }
}

/* The zip line, read again now that the axes are known: its keys, all
   axes, at least two, of one length. */
static tdv_status read_zip(tdv_sweep *sw, const char *text, tdv_err *err) {
  const char *p = text, *b, *e, *eq;
  int n = 0, len = -1, first = -1;
  for (int line = 1; line < sw->zip_line; line++) p = strchr(p, '\n') + 1;
  {
    const char *nl = strchr(p, '\n');
    size_t ln = nl ? (size_t)(nl - p) : strlen(p);
    eq = memchr(p, '=', ln);
    trim(eq + 1, value_end(eq + 1, ln - (size_t)(eq + 1 - p)), &b, &e);
  }
  while (b < e) {
    const char *comma = memchr(b, ',', (size_t)(e - b)), *kb, *ke;
    const char *stop = comma ? comma : e;
    int found = -1;
    char why[256];
    trim(b, (size_t)(stop - b), &kb, &ke);
    for (int i = 0; i < sw->naxes; i++)
      if (strlen(sw->axes[i].key) == (size_t)(ke - kb) &&
          !strncmp(sw->axes[i].key, kb, (size_t)(ke - kb)))
        found = i;
    if (found < 0) {
      snprintf(why, sizeof why, "'%.*s' is not an axis of this sweep",
               (int)(ke - kb > 60 ? 60 : ke - kb), kb);
      return bad(sw, sw->zip_line, "zip", why, err);
    }
    if (sw->axes[found].zipped) return bad(sw, sw->zip_line, "zip", "an axis named twice", err);
    if (len >= 0 && sw->axes[found].n != len) {
      snprintf(why, sizeof why, "zip axes of different lengths: %.60s has %d values, %.60s %d",
               sw->axes[first].key, len, sw->axes[found].key, sw->axes[found].n);
      return bad(sw, sw->zip_line, "zip", why, err);
    }
    if (first < 0) first = found;
    len = sw->axes[found].n;
    sw->axes[found].zipped = 1;
    n++;
    b = comma ? comma + 1 : e;
  }
  if (n < 2) return bad(sw, sw->zip_line, "zip", "needs two or more axes", err);
  return TDV_OK;
}

/* ---- [slurm] ---- */

#define SLURM_OFF(field) offsetof(tdv_sweep_slurm, field)
static const tdv_ini_section slurm_sections[] = {
    {"slurm", TDV_INI_ALWAYS, "the Slurm engine's sbatch options"}};
static const tdv_ini_key slurm_keys[] = {
    {"slurm", "time", TDV_INI_STRING, SLURM_OFF(time), 0, 64, NULL, 0, "sbatch --time per run"},
    {"slurm", "mem", TDV_INI_STRING, SLURM_OFF(mem), 0, 64, NULL, 0, "sbatch --mem per run"},
    {"slurm", "cpus_per_task", TDV_INI_INT, SLURM_OFF(cpus_per_task), 1, 1024, NULL, 0,
     "sbatch --cpus-per-task"},
    {"slurm", "options", TDV_INI_STRING, SLURM_OFF(options), 0, 512, NULL, 0,
     "more sbatch options, blank-separated"},
};
static const tdv_ini_schema slurm_schema = {slurm_sections, 1, slurm_keys,
                                            sizeof slurm_keys / sizeof slurm_keys[0]};

/* ---- [report] ---- */

#define REPORT_OFF(field) offsetof(tdv_sweep_report, field)
static const char *const report_kinds[] = {"total_strain", "traces", "source", "isogonal", NULL};
static const tdv_ini_section report_sections[] = {
    {"report", REPORT_OFF(present), "the figure `tdv report` makes of the finished sweep"}};
static const tdv_ini_key report_keys[] = {
    {"report", "kind", TDV_INI_CHOICE, REPORT_OFF(kind), 0, 0, report_kinds, TDV_INI_REQUIRED,
     "total_strain | traces | source | isogonal"},
    {"report", "window_start", TDV_INI_DOUBLE, REPORT_OFF(window_start), 0, 1e6, NULL, 0,
     "measurement window from, tau"},
    {"report", "window_end", TDV_INI_DOUBLE, REPORT_OFF(window_end), 0, 1e6, NULL, 0,
     "measurement window to, tau"},
    {"report", "fit_start", TDV_INI_DOUBLE, REPORT_OFF(fit_start), 0, 1e6, NULL, 0,
     "strain-rate fit from, tau"},
    {"report", "fit_end", TDV_INI_DOUBLE, REPORT_OFF(fit_end), 0, 1e6, NULL, 0,
     "strain-rate fit to, tau"},
    {"report", "x", TDV_INI_STRING, REPORT_OFF(x), 0, TDV_SWEEP_KEY_MAX, NULL, 0,
     "the axis on the figure's x (source, isogonal)"},
};
static const tdv_ini_schema report_schema = {report_sections, 1, report_keys,
                                             sizeof report_keys / sizeof report_keys[0]};

/* [report] read from its part of the text: the windows ordered, and x an
   axis of the sweep where the kind plots against one. */
static tdv_status read_report(tdv_sweep *sw, const char *report, tdv_err *err) {
  int lines[sizeof report_keys / sizeof report_keys[0]] = {0};
  tdv_sweep_report *r = &sw->report;
  tdv_status st = tdv_ini_load_string(report, sw->path, &report_schema, r, lines, err);
  if (st != TDV_OK || !r->present) return st;
  if (!(r->window_start < r->window_end))
    return TDV_FAIL(err, TDV_EPARSE, "sweep %s:%d: [report] window_end: %g is not after "
                    "window_start %g", sw->path, lines[2] ? lines[2] : lines[0], r->window_end,
                    r->window_start);
  if (!(r->fit_start < r->fit_end))
    return TDV_FAIL(err, TDV_EPARSE, "sweep %s:%d: [report] fit_end: %g is not after "
                    "fit_start %g", sw->path, lines[4] ? lines[4] : lines[0], r->fit_end,
                    r->fit_start);
  if (r->kind == TDV_REPORT_SOURCE && !r->x[0]) snprintf(r->x, sizeof r->x, "source.strength");
  if ((r->kind == TDV_REPORT_SOURCE || r->kind == TDV_REPORT_ISOGONAL) && axis_index(sw, r->x) < 0)
    return TDV_FAIL(err, TDV_EPARSE, "sweep %s:%d: [report] x: '%s' is not an axis of this sweep",
                    sw->path, lines[5] ? lines[5] : lines[0], r->x[0] ? r->x : "(none)");
  return TDV_OK;
}

/* ---- loading ---- */

int tdv_sweep_is_sweep_file(const char *path) {
  char *text = NULL, name[64];
  int found = 0;
  if (read_text(path, &text, NULL) == TDV_OK)
    for (const char *p = text; *p && !found;) {
      const char *nl = strchr(p, '\n');
      size_t n = nl ? (size_t)(nl - p) : strlen(p);
      const char *h = header_of(p, n, name, sizeof name);
      found = h && !strcmp(h, "sweep");
      p = nl ? nl + 1 : p + n;
    }
  free(text);
  return found;
}

void tdv_sweep_free(tdv_sweep *sw) {
  if (!sw) return;
  for (int i = 0; i < sw->naxes; i++) free(sw->axes[i].values);
  free(sw);
}

/* Points: the product of the group lengths (a zip group counts once). */
static tdv_status count_points(tdv_sweep *sw, tdv_err *err) {
  long p = 1;
  int zip_counted = 0;
  for (int i = 0; i < sw->naxes; i++) {
    if (sw->axes[i].zipped && zip_counted) continue;
    zip_counted |= sw->axes[i].zipped;
    p *= sw->axes[i].n;
    if (p * sw->replicates > SWEEP_RUNS_MAX)
      return TDV_FAIL(err, TDV_EPARSE, "sweep %s: more than %d runs", sw->path, SWEEP_RUNS_MAX);
  }
  sw->points = (int)p;
  return TDV_OK;
}

tdv_sweep *tdv_sweep_parse(const char *text, const char *name, tdv_err *err) {
  tdv_sweep *sw = tdvi_calloc(1, sizeof *sw, "sweep", err);
  const size_t n = text ? strlen(text) : 0;
  char *copy = NULL, *slurm = NULL, *report = NULL;
  tdv_status st = sw ? TDV_OK : TDV_ENOMEM;
  if (st == TDV_OK && (!text || !name)) st = TDV_FAIL(err, TDV_EINVAL, "sweep: NULL text or name");
  if (st == TDV_OK) {
    sw->path = name;
    sw->replicates = 1;
    sw->late = 0.1;
    sw->base = tdv_scene_default();
    snprintf(sw->slurm.time, sizeof sw->slurm.time, "01:00:00");
    snprintf(sw->slurm.mem, sizeof sw->slurm.mem, "1G");
    sw->slurm.cpus_per_task = 1;
    sw->report.window_start = 2.25; /* the reference's steps 450-490 at dt = 0.005 */
    sw->report.window_end = 2.45;
    sw->report.fit_start = 0.5; /* fig:tension-source C: t = 0.5-1.5 */
    sw->report.fit_end = 1.5;
    copy = tdvi_calloc(n + 1, 1, "sweep text", err);
    slurm = tdvi_calloc(n + 1, 1, "sweep text", err);
    report = tdvi_calloc(n + 1, 1, "sweep text", err);
    if (!copy || !slurm || !report) st = TDV_ENOMEM;
    else {
      memcpy(copy, text, n);
      for (size_t i = 0; i < n; i++) slurm[i] = report[i] = text[i] == '\n' ? '\n' : ' ';
    }
  }
  /* [sweep] lines first: a bad axis is named even when the scene part has
     errors of its own further down. */
  if (st == TDV_OK) st = split(sw, copy, slurm, report, on_sweep_line, err);
  if (st == TDV_OK) st = tdv_ini_load_string(copy, name, tdv_scene_schema(), &sw->base, NULL, err);
  if (st == TDV_OK) st = tdv_ini_load_string(slurm, name, &slurm_schema, &sw->slurm, NULL, err);
  if (st == TDV_OK) {
    sw->base.path = name;
    for (int i = 0; st == TDV_OK && i < sw->naxes; i++) st = check_values(sw, &sw->axes[i], err);
  }
  if (st == TDV_OK && sw->zip_line) st = read_zip(sw, text, err);
  if (st == TDV_OK) st = count_points(sw, err);
  if (st == TDV_OK) st = read_report(sw, report, err);
  free(copy);
  free(slurm);
  free(report);
  if (st != TDV_OK) {
    tdv_sweep_free(sw);
    return NULL;
  }
  return sw;
}

tdv_sweep *tdv_sweep_load(const char *path, tdv_err *err) {
  char *text = NULL;
  tdv_sweep *sw = NULL;
  if (!path) {
    TDV_FAIL(err, TDV_EINVAL, "sweep: NULL path");
    return NULL;
  }
  if (read_text(path, &text, err) == TDV_OK) sw = tdv_sweep_parse(text, path, err);
  free(text);
  return sw;
}

/* ---- accessors and runs ---- */

int tdv_sweep_points(const tdv_sweep *sw) { return sw->points; }
int tdv_sweep_replicates(const tdv_sweep *sw) { return sw->replicates; }
int tdv_sweep_runs(const tdv_sweep *sw) { return sw->points * sw->replicates; }
int tdv_sweep_axes(const tdv_sweep *sw) { return sw->naxes; }
const char *tdv_sweep_axis_key(const tdv_sweep *sw, int a) { return sw->axes[a].key; }
double tdv_sweep_late(const tdv_sweep *sw) { return sw->late; }
const tdv_sweep_slurm *tdv_sweep_slurm_opts(const tdv_sweep *sw) { return &sw->slurm; }
const tdv_sweep_report *tdv_sweep_report_opts(const tdv_sweep *sw) { return &sw->report; }
int tdv_sweep_axis_of(const tdv_sweep *sw, const char *key) { return axis_index(sw, key); }
const char *tdv_sweep_path(const tdv_sweep *sw) { return sw->path; }

/* The value index of every axis at point p: groups in file order, the
   first slowest; the zip group takes the place of its first axis. */
static void point_indices(const tdv_sweep *sw, int p, int *idx) {
  int zip_idx = -1;
  for (int i = sw->naxes - 1; i >= 0; i--) {
    const axis *a = &sw->axes[i];
    int first_zipped = a->zipped;
    for (int j = 0; j < i && first_zipped; j++) first_zipped = !sw->axes[j].zipped;
    if (a->zipped && !first_zipped) continue;
    idx[i] = p % a->n;
    p /= a->n;
    if (a->zipped) zip_idx = idx[i];
  }
  for (int i = 0; i < sw->naxes; i++)
    if (sw->axes[i].zipped) idx[i] = zip_idx;
}

static int digits(int v) {
  int d = 1;
  while (v >= 10) v /= 10, d++;
  return d;
}

tdv_status tdv_sweep_run_at(const tdv_sweep *sw, int i, tdv_sweep_run *run, tdv_err *err) {
  int idx[TDV_SWEEP_MAX_AXES];
  tdv_err e = {0};
  tdv_status st = TDV_OK;
  if (i < 0 || i >= tdv_sweep_runs(sw))
    return TDV_FAIL(err, TDV_EINVAL, "sweep: run %d outside [0, %d)", i, tdv_sweep_runs(sw));
  memset(run, 0, sizeof *run);
  run->index = i;
  run->point = i / sw->replicates;
  run->replicate = i % sw->replicates;
  {
    /* "p" and the index zero-padded to the digits of the last index. */
    char num[16];
    int pad = digits(sw->points - 1) - snprintf(num, sizeof num, "%d", run->point);
    snprintf(run->point_name, sizeof run->point_name, "p%.*s%s", pad > 0 ? pad : 0,
             "0000000000", num);
  }
  snprintf(run->name, sizeof run->name, "%s_r%d", run->point_name, run->replicate);
  point_indices(sw, run->point, idx);
  run->scene = sw->base;
  for (int a = 0; st == TDV_OK && a < sw->naxes; a++) {
    char assign[2 * SWEEP_VALUE_MAX + 2];
    run->values[a] = sw->axes[a].values[idx[a]];
    snprintf(assign, sizeof assign, "%s=%s", sw->axes[a].key, run->values[a]);
    st = tdv_scene_set(&run->scene, assign, &e); /* checked at load */
  }
  if (st == TDV_OK && (long)run->scene.seed + run->replicate > INT_MAX)
    st = TDV_FAIL(&e, TDV_EPARSE, "[run] seed %d + replicate %d exceeds %d", run->scene.seed,
                  run->replicate, INT_MAX);
  if (st == TDV_OK) {
    run->scene.seed += run->replicate;
    run->seed = run->scene.seed;
    st = tdv_scene_finish(&run->scene, &e);
  }
  run->ok = st == TDV_OK;
  if (!run->ok) snprintf(run->why, sizeof run->why, "%s", e.msg);
  return TDV_OK;
}
