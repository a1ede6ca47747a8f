/*
 * stroke_font.c -- the built-in stroke font of the pictures and cairo's
 * status as a tdv_status (stroke_font.h).
 */
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "stroke_font.h"

/* Glyphs as strokes on a grid 8 wide, baseline y = 0, x-height 8, cap
 * height 12, descenders to -4: "x,y x,y ..." polylines, "|" lifts the
 * pen.  Built in rather than taken from the system's fonts, so a picture
 * is the same on every machine and cairo never loads fontconfig. */
typedef struct glyph {
  char c;
  const char *path;
} glyph;

static const glyph kGlyphs[] = {
    {'0', "0,0 8,0 8,12 0,12 0,0"}, {'1', "2,10 4,12 4,0 | 2,0 6,0"},
    {'2', "0,12 8,12 8,6 0,6 0,0 8,0"}, {'3', "0,12 8,12 8,0 0,0 | 0,6 8,6"},
    {'4', "0,12 0,6 8,6 | 8,12 8,0"}, {'5', "8,12 0,12 0,6 8,6 8,0 0,0"},
    {'6', "8,12 0,12 0,0 8,0 8,6 0,6"}, {'7', "0,12 8,12 4,0"},
    {'8', "0,0 8,0 8,12 0,12 0,0 | 0,6 8,6"}, {'9', "8,6 0,6 0,12 8,12 8,0 0,0"},
    {'.', "3,0 5,0 5,2 3,2 3,0"}, {',', "4,2 4,0 2,-3"}, {'-', "1,6 7,6"},
    {'+', "1,6 7,6 | 4,3 4,9"}, {'=', "1,4 7,4 | 1,8 7,8"},
    {'(', "6,13 3,9 3,3 6,-1"}, {')', "2,13 5,9 5,3 2,-1"}, {'/', "1,0 7,12"},
    {':', "3,1 5,1 5,3 3,3 3,1 | 3,7 5,7 5,9 3,9 3,7"}, {'_', "0,-2 8,-2"},
    {'*', "4,3 4,11 | 1,5 7,9 | 1,9 7,5"}, {'<', "7,11 1,6 7,1"}, {'>', "1,11 7,6 1,1"},
    {'[', "6,13 3,13 3,-1 6,-1"}, {'^', "1,8 4,12 7,8"}, {']', "2,13 5,13 5,-1 2,-1"},
    {'%', "0,0 8,12 | 0,12 2,12 2,10 0,10 0,12 | 6,2 8,2 8,0 6,0 6,2"},
    {'a', "0,8 8,8 8,0 0,0 0,4 8,4"}, {'b', "0,12 0,0 8,0 8,8 0,8"},
    {'c', "8,8 0,8 0,0 8,0"}, {'d', "8,12 8,0 0,0 0,8 8,8"},
    {'e', "0,4 8,4 8,8 0,8 0,0 8,0"}, {'f', "7,12 3,12 3,0 | 0,8 6,8"},
    {'g', "8,8 0,8 0,0 8,0 | 8,8 8,-4 0,-4"}, {'h', "0,12 0,0 | 0,8 8,8 8,0"},
    {'i', "4,8 4,0 | 4,10 4,11"}, {'j', "5,8 5,-4 1,-4 | 5,10 5,11"},
    {'k', "0,12 0,0 | 0,3 7,8 | 2,5 7,0"}, {'l', "4,12 4,0"},
    {'m', "0,0 0,8 8,8 8,0 | 4,8 4,0"}, {'n', "0,0 0,8 8,8 8,0"},
    {'o', "0,0 8,0 8,8 0,8 0,0"}, {'p', "0,-4 0,8 8,8 8,0 0,0"},
    {'q', "8,-4 8,8 0,8 0,0 8,0"}, {'r', "0,0 0,8 | 0,6 2,8 7,8"},
    {'s', "8,8 0,8 0,4 8,4 8,0 0,0"}, {'t', "3,12 3,0 7,0 | 0,8 7,8"},
    {'u', "0,8 0,0 8,0 8,8"}, {'v', "0,8 4,0 8,8"}, {'w', "0,8 2,0 4,6 6,0 8,8"},
    {'x', "0,8 8,0 | 0,0 8,8"}, {'y', "0,8 0,0 8,0 | 8,8 8,-4 0,-4"},
    {'z', "0,8 8,8 0,0 8,0"}, {'A', "0,0 0,12 8,12 8,0 | 0,6 8,6"},
    {'B', "0,0 0,12 6,12 8,10 8,8 6,6 8,4 8,2 6,0 0,0 | 0,6 6,6"},
    {'C', "8,12 0,12 0,0 8,0"}, {'D', "0,0 0,12 5,12 8,9 8,3 5,0 0,0"},
    {'E', "8,12 0,12 0,0 8,0 | 0,6 6,6"}, {'F', "8,12 0,12 0,0 | 0,6 6,6"},
    {'G', "8,12 0,12 0,0 8,0 8,6 4,6"}, {'H', "0,12 0,0 | 8,12 8,0 | 0,6 8,6"},
    {'I', "2,12 6,12 | 4,12 4,0 | 2,0 6,0"}, {'J', "8,12 8,0 0,0 0,3"},
    {'K', "0,12 0,0 | 8,12 0,5 | 2,7 8,0"}, {'L', "0,12 0,0 8,0"},
    {'M', "0,0 0,12 4,6 8,12 8,0"}, {'N', "0,0 0,12 8,0 8,12"},
    {'O', "0,0 8,0 8,12 0,12 0,0"}, {'P', "0,0 0,12 8,12 8,6 0,6"},
    {'Q', "0,0 8,0 8,12 0,12 0,0 | 5,3 8,-1"}, {'R', "0,0 0,12 8,12 8,6 0,6 | 3,6 8,0"},
    {'S', "8,12 0,12 0,6 8,6 8,0 0,0"}, {'T', "0,12 8,12 | 4,12 4,0"},
    {'U', "0,12 0,0 8,0 8,12"}, {'V', "0,12 4,0 8,12"},
    {'W', "0,12 2,0 4,8 6,0 8,12"}, {'X', "0,12 8,0 | 0,0 8,12"},
    {'Y', "0,12 4,6 8,12 | 4,6 4,0"}, {'Z', "0,12 8,12 0,0 8,0"}};

/* Characters without a glyph are drawn as an empty box. */
static const char *glyph_path(char c) {
  size_t k;
  if (c == ' ') return "";
  for (k = 0; k < sizeof kGlyphs / sizeof kGlyphs[0]; ++k)
    if (kGlyphs[k].c == c) return kGlyphs[k].path;
  return "0,0 8,0 8,12 0,12 0,0";
}

void tdvi_draw_text(cairo_t *cr, double x, double y, double cap, const char *s) {
  const double u = cap / 12.0;
  cairo_set_line_width(cr, 1.4 * u);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (; *s; ++s, x += 12.0 * u) {
    const char *p = glyph_path(*s);
    int pen = 0;
    while (*p) {
      char *end;
      long gx, gy;
      if (*p == ' ') {
        ++p;
        continue;
      }
      if (*p == '|') {
        pen = 0;
        ++p;
        continue;
      }
      gx = strtol(p, &end, 10);
      gy = strtol(end + 1, &end, 10); /* skip the comma */
      p = end;
      if (pen) cairo_line_to(cr, x + u * gx, y - u * gy);
      else cairo_move_to(cr, x + u * gx, y - u * gy);
      pen = 1;
    }
  }
  cairo_stroke(cr);
}

double tdvi_text_width(double cap, const char *s) {
  return TDVI_FONT_ADVANCE * cap * (double)strlen(s);
}

tdv_status tdvi_from_cairo(cairo_status_t cs, const char *module, const char *path,
                           tdv_err *err) {
  if (cs == CAIRO_STATUS_SUCCESS) return TDV_OK;
  if (cs == CAIRO_STATUS_NO_MEMORY)
    return TDV_FAIL(err, TDV_ENOMEM, "%s: cairo: %s", module, cairo_status_to_string(cs));
  return TDV_FAIL(err, TDV_EIO, "%s %s: cairo: %s", module, path, cairo_status_to_string(cs));
}
